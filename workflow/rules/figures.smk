# Figures 2-7 (PNG and PDF), and the tables behind figures 6 and 7.


rule fig2_temperature:
    input:
        series=ensemble_series(config["figures"]["temperature"]["ensemble"], config["figures"]["temperature"]["n"]),
    output:
        png=report(f"{OUT}/figures/fig2_temperature.png", caption="../report/fig2.rst", category="Figures"),
        pdf=f"{OUT}/figures/fig2_temperature.pdf",
    log:
        f"{OUT}/logs/fig2.log",
    params:
        style=STYLE,
        plots=PLOTS,
    conda:
        ENV
    script:
        "../scripts/fig_temperature.py"


rule fig3_log_temperature:
    input:
        series=ensemble_series(config["figures"]["temperature"]["ensemble"], config["figures"]["temperature"]["n"]),
        fits=rules.haff_fits.output[0],
    output:
        png=report(f"{OUT}/figures/fig3_log_temperature.png", caption="../report/fig3.rst", category="Figures"),
        pdf=f"{OUT}/figures/fig3_log_temperature.pdf",
    log:
        f"{OUT}/logs/fig3.log",
    params:
        style=STYLE,
        plots=PLOTS,
    conda:
        ENV
    script:
        "../scripts/fig_temperature.py"


rule fig4_haff_fit:
    input:
        fits=rules.haff_fits.output[0],
        k=rules.k_regression.output[0],
    output:
        png=report(f"{OUT}/figures/fig4_haff_fit.png", caption="../report/fig4.rst", category="Figures"),
        pdf=f"{OUT}/figures/fig4_haff_fit.pdf",
    log:
        f"{OUT}/logs/fig4.log",
    params:
        style=STYLE,
        plots=PLOTS,
    conda:
        ENV
    script:
        "../scripts/fig_haff.py"


rule fig5_k_vs_n:
    input:
        k=rules.k_regression.output[0],
    output:
        png=report(f"{OUT}/figures/fig5_k_vs_n.png", caption="../report/fig5.rst", category="Figures"),
        pdf=f"{OUT}/figures/fig5_k_vs_n.pdf",
    log:
        f"{OUT}/logs/fig5.log",
    params:
        style=STYLE,
        plots=PLOTS,
    conda:
        ENV
    script:
        "../scripts/fig_k.py"


rule clusters:
    input:
        runs=ensemble_runs(config["figures"]["clusters"]["ensemble"]),
    output:
        report(f"{OUT}/tables/clusters.csv", caption="../report/clusters.rst", category="Tables"),
    log:
        f"{OUT}/logs/clusters.log",
    params:
        gap_fraction=config["figures"]["clusters"]["gap_fraction"],
        min_grains=config["figures"]["clusters"]["min_grains"],
        analysis=ANALYSIS,
    conda:
        ENV
    script:
        "../scripts/clusters.py"


rule fig6_clusters:
    input:
        run=gw.run_path(
            OUT,
            config["figures"]["clusters"]["ensemble"],
            ensemble(config["figures"]["clusters"]["ensemble"])["n"][0],
            ensemble(config["figures"]["clusters"]["ensemble"])["alpha"][0],
            config["figures"]["clusters"]["seed"],
        ),
        clusters=rules.clusters.output[0],
    output:
        png=report(f"{OUT}/figures/fig6_clusters.png", caption="../report/fig6.rst", category="Figures"),
        pdf=f"{OUT}/figures/fig6_clusters.pdf",
    log:
        f"{OUT}/logs/fig6.log",
    params:
        seed=config["figures"]["clusters"]["seed"],
        style=STYLE,
        plots=PLOTS,
    conda:
        ENV
    script:
        "../scripts/fig_clusters.py"


rule velocity:
    input:
        runs=ensemble_runs(config["figures"]["velocity"]["ensemble"]),
    output:
        f"{OUT}/tables/velocity_distributions.nc",
    log:
        f"{OUT}/logs/velocity.log",
    params:
        analysis=ANALYSIS,
    conda:
        ENV
    script:
        "../scripts/velocity.py"


rule fig7_velocity_distributions:
    input:
        pooled=rules.velocity.output[0],
    output:
        png=report(f"{OUT}/figures/fig7_velocity_distributions.png", caption="../report/fig7.rst", category="Figures"),
        pdf=f"{OUT}/figures/fig7_velocity_distributions.pdf",
    log:
        f"{OUT}/logs/fig7.log",
    params:
        style=STYLE,
        plots=PLOTS,
    conda:
        ENV
    script:
        "../scripts/fig_velocity.py"
