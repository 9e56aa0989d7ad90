"""Floor 2: vibration under a cone row (thesis chapters 2-5).

Damping models (:mod:`.damping`), the impulse-train excitation (:mod:`.excitation`), impulse responses
(:mod:`.response`), the exact steady-state energy (:mod:`.energy`; the closed forms
:mod:`.periodic`, :mod:`.pulse`, :mod:`.pulse_integrals`), independent time-domain references
(:mod:`.time_domain`) and input shaping (:mod:`.shaping`); the computations and figures notebooks 02, 03 and 05
show (:mod:`.chapter2`, :mod:`.figures_chapter2`, :mod:`.impulse_checks`, :mod:`.figures_response`,
:mod:`.figures_run`, :mod:`.plots`).
"""
