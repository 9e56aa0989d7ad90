"""Floor 3: insert-pattern optimisation (thesis chapters 5-6): objectives, global and local search, the MATLAB ga port."""
