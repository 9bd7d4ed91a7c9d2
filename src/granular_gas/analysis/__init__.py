"""Analysis of run files: ensembles over seeds, Haff fits, clusters, distributions."""
