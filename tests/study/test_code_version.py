from ringsuite.study.code_version import code_version, module_closure


def _pkg(tmp_path):
    root = tmp_path / "pkg"
    (root / "sub").mkdir(parents=True)
    (root / "report").mkdir()
    files = {
        "__init__.py": "from pkg.base import X\n",
        "base.py": "X = 1\n",
        "model.py": "import numpy\nfrom pkg import helper\n\ndef f():\n    from .sub import deep\n",
        "helper.py": "from . import base\n",
        "sub/__init__.py": "",
        "sub/deep.py": "from ..base import X\n",
        "other.py": "import pkg.base\n",
        "report/__init__.py": "",
        "report/tables.py": "import pkg.only_for_report\n",
        "only_for_report.py": "",
        "user.py": "from pkg.report import tables\n",
    }
    for name, text in files.items():
        (root / name).write_text(text)
    return root


def test_closure_follows_absolute_relative_and_nested_imports(tmp_path):
    root = _pkg(tmp_path)
    names = [p.relative_to(root).as_posix() for p in module_closure("pkg.model", root)]
    assert names == ["__init__.py", "base.py", "helper.py", "model.py", "sub/__init__.py",
                     "sub/deep.py"]
    assert "other.py" not in names


def test_presentation_modules_are_not_followed(tmp_path):
    root = _pkg(tmp_path)
    names = [p.relative_to(root).as_posix() for p in module_closure("pkg.user", root)]
    assert "report/tables.py" not in names and "only_for_report.py" not in names
    # a kind function living in an excluded module still hashes that module
    names = [p.relative_to(root).as_posix() for p in module_closure("pkg.report.tables", root)]
    assert names == ["__init__.py", "base.py", "only_for_report.py", "report/tables.py"]


def test_versions_of_this_package():
    whole = code_version()
    euler = code_version("ringsuite.study.kinds.euler")
    assert len(whole) == 16 and len(euler) == 16 and whole != euler
    assert code_version("ringsuite.study.kinds.euler") == euler           # cached, stable
    root = module_closure("ringsuite")[0].parent
    files = {p.relative_to(root).as_posix()
             for p in module_closure("ringsuite.study.kinds.euler")}
    assert {"study/kinds/euler.py", "beam/euler.py", "study/registry.py",
            "study/case_result.py"} <= files
    assert not any(f.startswith(("report/", "cli/")) for f in files)
    assert "study/store.py" not in files and "study/runner.py" not in files
    assert code_version("not_a_ringsuite_module") != whole
