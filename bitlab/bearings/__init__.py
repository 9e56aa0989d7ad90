"""Floor 2: sealed tapered roller bearings of the cone (thesis chapters 7-9), independent of the vibration half.

Ratings, life and contact stress (:mod:`.rating`, the ISO formulas in :mod:`.formulas`), cone loads (:mod:`.cone_loads`), the design search
(:mod:`.design`) and seal selection (:mod:`.seals`); the figures (:mod:`.figures`) and tables
(:mod:`.chapter7`, :mod:`.design_tables`, :mod:`.parts`) of notebooks 07-09.
"""
