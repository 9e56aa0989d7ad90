"""Floor 3: the test rig of chapter 10: test plan (:mod:`.plan`), record checking (:mod:`.records`) and spectra
(:mod:`.spectra`)."""
