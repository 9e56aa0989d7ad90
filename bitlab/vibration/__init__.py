"""Floor 2: vibration under a cone row (thesis chapters 2-5).

Damping models (:mod:`.damping`), the impulse-train excitation (:mod:`.excitation`), impulse responses
(:mod:`.response`), the exact steady-state energy (:mod:`.energy`, the public calls; the one engine
:mod:`.steady` with what the inserts deliver, :mod:`.strikes` and :mod:`.pulse_shape`, its phasor recursion
:mod:`.phasors`, its segment integrals :mod:`.segments` and the mode truncation :mod:`.reduced`; the expected
energy under insert scatter :mod:`.robust`), independent references (:mod:`.time_domain`,
:mod:`.pulse_reference`, :mod:`.fourier_reference`) and input shaping (:mod:`.shaping`); the computations and figures notebooks 02, 03 and 05
show (:mod:`.chapter2`, :mod:`.impulse_checks`, :mod:`.figures`).
"""
