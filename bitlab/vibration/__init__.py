"""Floor 2: vibration under a cone row (thesis chapters 2-5).

Damping models (:mod:`.damping`), the impulse-train excitation (:mod:`.excitation`), impulse responses
(:mod:`.response`), the exact steady-state energy (:mod:`.energy`), independent time-domain references
(:mod:`.time_domain`) and input shaping (:mod:`.shaping`).
"""
