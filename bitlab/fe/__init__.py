"""Floor 1: the finite-element drillstring (thesis chapters 3-4).

Element matrices (:mod:`.elements`, eqs. 3-1..3-8), the assembled string (:mod:`.drillstring`), modal
analysis (:mod:`.modal`) and closed-form solutions used as checks (:mod:`.analytic`); notebook 03's element checks
(:mod:`.element_checks`), notebook 04's model checks and figures (:mod:`.model_checks`, :mod:`.figures`).
"""
