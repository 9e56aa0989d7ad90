"""Floor 4: reproduction of the thesis: chapter-6 cases, comparisons, chapter-11 studies and the claims table."""
