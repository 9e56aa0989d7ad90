"""Floor 5: the user's doors: papermill parameters, sweeps and the ``bitlab`` command line."""
