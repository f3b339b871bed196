# The README's Python session runs as printed (on a tiny campaign database).
import pathlib
import re
import shutil

import pytest

README = pathlib.Path(__file__).resolve().parents[2] / "README.md"


def test_readme_session(tmp_path, campaign_db, monkeypatch, capsys):
    pytest.importorskip("pandas")
    section = README.read_text().split("\n## Python\n", 1)[1].split("\n## ", 1)[0]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    shutil.copy(campaign_db, tmp_path / "campaign.db")
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README.md", "exec"), {})
    out = capsys.readouterr().out
    assert "configurations, best" in out
    assert out.count("mu 0.") == 3
    assert "Q1 (best)" in out
