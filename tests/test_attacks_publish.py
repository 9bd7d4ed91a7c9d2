"""The publish rule and outdir must never delete or overwrite tracked files
outside results/ (issue 24, item 1)."""

import shutil
import subprocess

import pytest

from conftest import ROOT, copy_workflow, snakemake

pytestmark = pytest.mark.workflow


def git(wd, *args):
    return subprocess.run(["git", *args], cwd=wd, capture_output=True, text=True, check=True).stdout


@pytest.fixture
def project(tmp_path):
    """A copy of the workflow with the README and the gallery tracked in git."""
    if shutil.which("git") is None:
        pytest.skip("git is not installed")
    copy_workflow(tmp_path)
    shutil.copy(ROOT / "README.md", tmp_path / "README.md")
    shutil.copytree(ROOT / "docs", tmp_path / "docs")
    git(tmp_path, "init", "-q")
    git(tmp_path, "add", "README.md", "docs")
    git(tmp_path, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "gallery")
    return tmp_path


def test_a_failed_publish_leaves_the_gallery_and_readme_as_they_were(project):
    gallery = sorted((project / "docs" / "figures").glob("*.png"))
    assert len(gallery) >= 10
    # the publish rule's inputs, as a finished run leaves them (new figures: different bytes)
    (project / "out" / "figures").mkdir(parents=True)
    for png in gallery:
        (project / "out" / "figures" / png.name).write_bytes(b"new " + png.read_bytes())
    (project / "out" / "readme_block.md").write_text("<!-- results:begin -->\nnew numbers\n<!-- results:end -->\n")
    (project / "out" / "results.md").write_text("# Results\n\nnew numbers\n")
    readme = project / "README.md"
    readme.write_text(readme.read_text().replace("<!-- results:end -->", "x"))  # the splice must fail
    git(project, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qam", "a README without its end marker")
    proc = snakemake(project, "--config", "publish=True", "--allowed-rules", "publish", "--", "out/published.flag", check=False)
    assert proc.returncode != 0, proc.stdout + proc.stderr
    assert "results block" in proc.stdout + proc.stderr
    # nothing deleted, nothing changed, no temporary files left
    assert git(project, "status", "--porcelain", "--untracked-files=all", "--", "docs", "README.md") == ""
    assert not (project / "out" / "published.flag").exists()


def test_a_publish_writes_the_gallery_and_only_a_flag_under_the_outdir(project):
    gallery = sorted((project / "docs" / "figures").glob("*.png"))
    (project / "out" / "figures").mkdir(parents=True)
    for png in gallery:
        (project / "out" / "figures" / png.name).write_bytes(b"new " + png.read_bytes())
    (project / "out" / "readme_block.md").write_text("<!-- results:begin -->\nnew numbers\n<!-- results:end -->\n")
    (project / "out" / "results.md").write_text("# Results\n\nnew numbers\n")
    # a gallery row edited by hand: the publish writes the studies' gallery back
    readme = project / "README.md"
    from granular_gas import studies

    assert studies.gallery() in readme.read_text()
    readme.write_text(readme.read_text().replace("| Fig. 2: T(τ) for several α |", "| edited by hand |"))
    git(project, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qam", "a gallery edited by hand")
    snakemake(project, "--config", "publish=True", "--allowed-rules", "publish", "--", "out/published.flag")
    assert studies.gallery() in readme.read_text() and "edited by hand" not in readme.read_text()
    changed = git(project, "status", "--porcelain", "--untracked-files=all", "--", "docs", "README.md").splitlines()
    names = {line.split()[-1] for line in changed}
    assert "README.md" in names and len(names) > 10  # the README and the quick preset's figures
    assert names <= {"README.md", "docs/results.md"} | {f"docs/figures/{p.name}" for p in gallery}
    assert all(line.startswith((" M", "??")) for line in changed)  # modified or the new results page, none deleted
    assert "new numbers" in (project / "README.md").read_text()
    assert (project / "docs" / "results.md").read_text() == "# Results\n\nnew numbers\n"
    assert (project / "out" / "published.flag").exists()


@pytest.mark.parametrize("outdir", ["docs", "workflow/rules"])
def test_an_outdir_over_tracked_files_is_refused_before_any_job(project, outdir):
    proc = snakemake(project, "-n", "--config", f"outdir={outdir}", check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0, out
    assert "outdir" in out and "tracked" in out, out[-2000:]


def test_which_outdirs_hold_tracked_files():
    from granular_gas.workflow import outdir_problem

    for ok in ("results", "results/quick", "out", "/tmp/granular-gas-elsewhere"):
        assert outdir_problem(ok, root=ROOT) is None, ok
    for bad in ("docs", "docs/figures", "src/granular_gas", "tests", "README.md", str(ROOT), str(ROOT.parent)):
        assert outdir_problem(bad, root=ROOT), bad
