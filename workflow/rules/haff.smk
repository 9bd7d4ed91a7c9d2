# Haff's law: 2 gamma +- se per (n, alpha), then the slope k per n.


rule haff_fits:
    input:
        ensemble_series(config["haff_fit"]["ensemble"]),
    output:
        report(
            f"{OUT}/tables/haff_fits.csv",
            caption="../report/haff_fits.rst",
            category="Tables",
        ),
    log:
        f"{OUT}/logs/haff_fits.log",
    params:
        depth=config["haff_fit"]["depth"],
        collapse_margin=config["haff_fit"]["collapse_margin"],
        min_points=config["haff_fit"]["min_points"],
        analysis=ANALYSIS,
    conda:
        ENV
    script:
        "../scripts/haff_fits.py"


rule k_regression:
    input:
        fits=rules.haff_fits.output[0],
    output:
        report(
            f"{OUT}/tables/k_vs_n.csv",
            caption="../report/k_vs_n.rst",
            category="Tables",
        ),
    log:
        f"{OUT}/logs/k_regression.log",
    params:
        analysis=ANALYSIS,
    conda:
        ENV
    script:
        "../scripts/k_regression.py"
