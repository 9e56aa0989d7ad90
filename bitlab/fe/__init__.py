"""Floor 1: the finite-element drillstring (thesis chapters 3-4).

Element matrices (:mod:`.elements`, eqs. 3-1..3-8), the assembled string (:mod:`.drillstring`), modal
analysis (:mod:`.modal`) and closed-form solutions used as checks (:mod:`.analytic`).
"""
