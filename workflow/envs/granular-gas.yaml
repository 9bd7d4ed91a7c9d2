# The software of every rule, for `snakemake --use-conda` (not needed when the
# package is installed as the README shows; this pins the same dependencies).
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
