"""``snakemake --report`` as a newcomer meets it: the README says how to call it
after the quick preset, every caption renders without a docutils system message,
and the test install (which includes the workflow's) builds one."""

import copy
import pathlib
import re
import warnings

import pytest
import yaml

from granular_gas import studies

from conftest import ROOT, snakemake

REPORT = ROOT / "workflow" / "report"
# what docutils writes into the HTML when a caption does not parse
# (for example |g| read as a substitution reference)
SYSTEM_MESSAGE = re.compile(r"system-message|System Message|Docutils System Messages")


def _merged(base, extra):
    out = copy.deepcopy(base)
    for key, value in extra.items():
        out[key] = _merged(out[key], value) if isinstance(value, dict) and isinstance(out.get(key), dict) else value
    return out


def _configs():
    default = yaml.safe_load((ROOT / "config.yaml").read_text())
    quick = yaml.safe_load((ROOT / "workflow" / "presets" / "quick.yaml").read_text())
    return {"default": default, "quick": _merged(default, quick)}


def _render(text, config):
    """A caption as Snakemake's report renders it: Jinja with ``snakemake.config``, then docutils."""
    import jinja2
    from docutils.core import publish_parts

    class Snakemake:
        pass

    smk = Snakemake()
    smk.config = config
    text = jinja2.Template(text).render(snakemake=smk)
    # Snakemake's own call (publish_parts with docutils' default settings); no stderr noise here
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PendingDeprecationWarning)  # writer_name, as Snakemake calls it
        return publish_parts(text, writer_name="html", settings_overrides={"warning_stream": False})["body"]


def test_every_caption_renders_without_a_docutils_message(tmp_path):
    from granular_gas.config import expand

    bad = []
    for preset, config in _configs().items():
        # the figures' captions as the workflow writes them from the studies' CAPTIONS ...
        files = studies.write_captions(expand(config), tmp_path / preset)
        assert sorted(files) == sorted(caption for figures in studies.FIGURES.values() for _, caption, _ in figures.values())
        # ... and the report's own pages, Jinja templates of Snakemake's config
        for path in [pathlib.Path(p) for p in files.values()] + sorted(REPORT.glob("*.rst")):
            if SYSTEM_MESSAGE.search(body := _render(path.read_text(), config)):
                bad.append(f"{path.name} ({preset} config):\n{body}")
    assert not bad, "\n\n".join(bad)


def test_each_figure_has_its_caption_beside_its_plot_and_its_words_filled_in():
    from granular_gas.config import expand

    config = expand(_configs()["quick"])
    for name, figures in studies.FIGURES.items():
        texts = studies.captions(name, config)
        assert set(texts) == set(figures), name
        for key, text in texts.items():
            assert "{" not in text and "}" not in text, (name, key, text)  # every field filled in (and no Jinja)
    assert f"``{config['figures']['clusters']['ensemble']}``" in studies.captions("clusters", config)["fig6"]
    assert f"at least {config['figures']['clusters']['min_grains']} " in studies.captions("clusters", config)["fig6"]


def test_the_caption_files_are_rewritten_only_when_their_words_change(tmp_path):
    import os

    from granular_gas.config import expand

    config = expand(_configs()["quick"])
    files = studies.write_captions(config, tmp_path)
    path = files["fig6.rst"]
    os.utime(path, ns=(0, 0))
    studies.write_captions(config, tmp_path)
    assert os.stat(path).st_mtime_ns == 0
    config["figures"]["clusters"]["min_grains"] += 1
    studies.write_captions(config, tmp_path)
    assert f"at least {config['figures']['clusters']['min_grains']} " in pathlib.Path(path).read_text()


def test_the_readme_gallery_is_the_studies_gallery():
    # the gallery's words live beside each study's plot (GALLERY); the README shows them, between
    # the markers the publish step splices at
    from granular_gas.report import gallery_block

    assert gallery_block(studies.gallery()) in (ROOT / "README.md").read_text()
    assert studies.gallery().count("docs/figures/") == 6  # figures 2-7 of the paper


def test_readme_gives_the_report_command_of_each_preset():
    text = (ROOT / "README.md").read_text()
    assert "snakemake --report report.html" in text
    # after the quick preset, the report must be asked for with the same configfile,
    # or Snakemake looks for the default run's figures
    assert "snakemake --configfile workflow/presets/quick.yaml --report" in text


@pytest.mark.workflow
def test_report_of_the_quick_preset_has_no_docutils_message(quick_workflow):
    snakemake(quick_workflow, "--report", "report-quick.html", cores=False)
    html = (quick_workflow / "report-quick.html").read_text(errors="replace")
    for name in ("fig2_temperature", "molecular_chaos"):
        assert name in html
    found = SYSTEM_MESSAGE.search(html)
    assert not found, html[max(0, found.start() - 500): found.end() + 500]


def test_the_readme_block_is_a_table_of_headlines_each_from_an_existing_table(quick_workflow):
    import json

    from granular_gas import report

    out = quick_workflow / "out"
    summaries = {name: json.loads((out / "summaries" / f"{name}.json").read_text()) for name in studies.STUDIES
                 if (out / "summaries" / f"{name}.json").exists()}
    rows = report.headline_rows(summaries)
    with_headline = [s for s in summaries if hasattr(studies.module(s), "headline")]
    assert len(with_headline) >= 8 and len(rows) >= len(with_headline), (with_headline, rows)
    for quantity, value, source in rows:
        assert quantity and value and (out / source).exists(), (quantity, value, source)
    block = (out / "readme_block.md").read_text()
    assert block == report.readme_block(summaries) + "\n"  # what the rule wrote
    assert all(len(line) <= 200 for line in block.splitlines())
    page = (out / "results.md").read_text()
    assert page == report.results_page(summaries) and page.count("\n|") > 20
    assert max(map(len, page.splitlines())) <= 300


def test_splice_replaces_the_gallery_and_names_a_missing_block():
    from granular_gas.report import GALLERY_BEGIN, GALLERY_END, gallery_block, splice

    text = f"intro\n{GALLERY_BEGIN}\n\n| old | table |\n\n{GALLERY_END}\nafter\n"
    out = splice(text, gallery_block("| new | table |"), GALLERY_BEGIN, GALLERY_END)
    assert out == f"intro\n{gallery_block('| new | table |')}\nafter\n"
    with pytest.raises(ValueError, match="no gallery block"):
        splice("intro\n| a table without markers |\n", gallery_block("x"), GALLERY_BEGIN, GALLERY_END)
