# agents tests (issue 7).
