"""Floor 3: the test rig of chapter 10: test plan (:mod:`.plan`) and record checking and spectra (:mod:`.records`)."""
