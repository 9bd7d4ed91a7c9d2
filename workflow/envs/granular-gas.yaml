# The workflow's software as a conda environment, for machines where conda is
# the way to install (`conda env create -f workflow/envs/granular-gas.yaml`,
# then run snakemake from it).  Rules are `run:` blocks executed in Snakemake's
# own process, so they take the environment Snakemake runs in (Snakemake's
# per-rule `--use-conda` does not apply to `run:`); not needed when the package
# is installed as the README shows.  Pins the same dependencies.
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python =3.11
  - numpy >=1.26
  - numba >=0.59
  - pandas >=2.1
  - xarray >=2024.1
  - netcdf4 >=1.6
  - matplotlib-base >=3.8
  - pip
  - pip:
      # the package itself, from this repository (path relative to this file)
      - ../..
