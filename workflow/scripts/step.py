# Every rule's script: the step it names (params.step) is a function of granular_gas.studies.entry.
from granular_gas.studies.entry import run

run(snakemake)  # noqa: F821
