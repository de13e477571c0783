"""Every command the docs give exists: modules, their options, CLI subcommands, Snakemake targets and profiles.

Commands are collected from the code of README.md, docs/*.md and docs/model/*.md (fenced blocks and inline
code spans; ``&&``, ``;`` and ``|`` split a line into commands; wrappers such as ``/usr/bin/time -v`` before the
command are skipped): ``python -m sloshride...``, ``sloshride <subcommand>`` and ``snakemake ...``. A module must
be found (``importlib.util.find_spec``) and answer ``--help`` with exit status 0, and every ``--option`` the docs
pass it must be in that help; a ``sloshride`` subcommand is checked as ``python -m sloshride.cli <subcommand>
--help`` (this tree's code, not an installed script). Snakemake targets must be target rules of this Snakefile
with config.yaml and a file target (a path) must be known to one dry run (``snakemake -n`` of all of them at
once), ``--forcerun`` names rules, ``--profile``/``--workflow-profile`` name profile directories and ``--config``
keys are config keys (one ``--list-target-rules`` and one ``--list-rules`` run for all of them). Placeholders
(``...``, ``FILE...``) are skipped.
"""

from __future__ import annotations

import importlib.util
import re
import shlex
import subprocess
import sys
from functools import cache

import pytest
import yaml
from conftest import ROOT

PAGES = ["README.md", *(str(p.relative_to(ROOT)) for p in sorted((ROOT / "docs").glob("*.md"))),
         *(str(p.relative_to(ROOT)) for p in sorted((ROOT / "docs/model").glob("*.md")))]
#: A fenced block, or an inline code span (which may wrap onto the next line of its paragraph).
CODE = re.compile(r"^```[^\n]*\n(?P<block>.*?)^```|`(?P<span>(?:[^`\n]|\n(?!\n))+)`", re.DOTALL | re.MULTILINE)
PROGRAMS = ("python", "snakemake", "sloshride")
#: Snakemake options of the docs that take one value (attached as in ``-j2`` or as the next word).
SNAKEMAKE_VALUED = ("-j", "--cores", "--jobs", "--report", "--directory", "--snakefile", "--configfile",
                    "--profile", "--workflow-profile")


def doc_commands() -> list[tuple[str, tuple[str, ...]]]:
    """(page, words) of every documented command, in page order, duplicates dropped."""
    found = {}
    for page in PAGES:
        for m in CODE.finditer((ROOT / page).read_text()):
            lines = m.group("block").splitlines() if m.group("block") is not None else [m.group("span")]
            for line in (ln.replace("\n", " ") for ln in lines):
                for part in re.split(r"&&|;|\|", line.split(" #")[0]):
                    try:
                        words = shlex.split(part)
                    except ValueError:  # an unbalanced quote: not a command
                        continue
                    start = next((i for i, w in enumerate(words) if w in PROGRAMS), None)
                    if start is None:
                        continue
                    words = tuple(words[start:])
                    if words[0] == "python" and not (len(words) > 2 and words[1] == "-m"
                                                     and words[2].split(".")[0] == "sloshride"):
                        continue  # python -m pip, python -m pytest: not ours
                    if words[0] == "sloshride" and (len(words) < 2 or not re.fullmatch(r"[a-z][a-z-]*", words[1])):
                        continue  # the name in prose, not a subcommand
                    found.setdefault(words, page)
    return [(page, words) for words, page in found.items()]


COMMANDS = doc_commands()


def _options(words: tuple[str, ...]) -> list[str]:
    return [w.split("=")[0] for w in words if w.startswith("--")]


@cache
def _help(*module_and_args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", *module_and_args, "--help"], cwd=ROOT, capture_output=True,
                          text=True, timeout=120, check=False)


@cache
def _snakemake_list(option: str) -> set[str]:
    proc = subprocess.run([sys.executable, "-m", "snakemake", option], cwd=ROOT, capture_output=True, text=True,
                          timeout=300, check=False)
    assert proc.returncode == 0, proc.stderr[-2000:]
    return set(proc.stdout.split())


def _snakemake_arguments(words: tuple[str, ...]) -> dict[str, list[str]]:
    """Targets, --forcerun rules, profiles and --config keys of one snakemake command line."""
    out: dict[str, list[str]] = {"targets": [], "forcerun": [], "profiles": [], "config": []}
    i, words = 0, list(words[1:])
    while i < len(words):
        w = words[i]
        if w in ("--config", "--forcerun"):  # several values, up to the next option
            j = i + 1
            while j < len(words) and not words[j].startswith("-") and (w == "--forcerun" or "=" in words[j]):
                out["forcerun" if w == "--forcerun" else "config"].append(words[j].split("=")[0])
                j += 1
            i = j
            continue
        if w in SNAKEMAKE_VALUED:
            if w in ("--profile", "--workflow-profile"):
                out["profiles"].append(words[i + 1])
            i += 2
            continue
        if not w.startswith("-") and not w.endswith("..."):  # "...": a placeholder
            out["targets"].append(w)
        i += 1
    return out


def test_the_docs_give_commands_of_every_kind():
    kinds = {words[0] for _, words in COMMANDS}
    assert kinds == set(PROGRAMS), kinds
    assert len(COMMANDS) >= 10


@pytest.mark.parametrize("module", sorted({w[2] for _, w in COMMANDS if w[0] == "python"}))
def test_documented_modules_exist_and_take_their_documented_options(module):
    assert importlib.util.find_spec(module) is not None, f"{module}: no such module"
    proc = _help(module)
    assert proc.returncode == 0, f"python -m {module} --help: {proc.stderr[-2000:]}"
    for page, words in COMMANDS:
        if words[0] == "python" and words[2] == module:
            missing = [o for o in _options(words) if o not in proc.stdout]
            assert not missing, f"{page}: `{shlex.join(words)}`: {missing} not in `python -m {module} --help`"


@pytest.mark.parametrize("command", sorted({w[1] for _, w in COMMANDS if w[0] == "sloshride"}))
def test_documented_cli_subcommands_exist(command):
    proc = _help("sloshride.cli", command)
    assert proc.returncode == 0, f"sloshride {command} --help: {proc.stderr[-2000:]}"
    for page, words in COMMANDS:
        if words[0] == "sloshride" and words[1] == command:
            missing = [o for o in _options(words) if o not in proc.stdout]
            assert not missing, f"{page}: `{shlex.join(words)}`: {missing} not in `sloshride {command} --help`"


def test_documented_snakemake_targets_rules_profiles_and_config_keys_exist():
    schema = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    problems, files = [], {}
    for page, words in COMMANDS:
        if words[0] != "snakemake":
            continue
        args = _snakemake_arguments(words)
        files.update((t, f"{page}: `{shlex.join(words)}`") for t in args["targets"] if "/" in t)
        bad = ([f"target {t!r}" for t in args["targets"]
                if "/" not in t and t not in _snakemake_list("--list-target-rules")]
               + [f"rule {r!r}" for r in args["forcerun"] if r not in _snakemake_list("--list-rules")]
               + [f"profile {p!r}" for p in args["profiles"] if not (ROOT / p / "config.yaml").is_file()]
               + [f"config key {k!r}" for k in args["config"] if k not in schema["properties"]])
        problems += [f"{page}: `{shlex.join(words)}`: {b}" for b in bad]
    if files:  # file targets: one dry run for all of them
        proc = subprocess.run([sys.executable, "-m", "snakemake", "-n", *files], cwd=ROOT, capture_output=True,
                              text=True, timeout=300, check=False)
        if proc.returncode != 0:
            problems.append(f"dry run of the file targets {sorted(files.values())} failed: {proc.stderr[-2000:]}")
    assert not problems, "\n".join(problems)


def test_snakemake_arguments_are_told_apart():
    line = ("snakemake", "-j2", "--quiet", "--config", "dataset=paper", "--forcerun", "sweep_batch", "sweep")
    assert _snakemake_arguments(line) == {"targets": [], "forcerun": ["sweep_batch", "sweep"], "profiles": [],
                                          "config": ["dataset"]}
    line = ("snakemake", "--profile", "workflow/profiles/slurm", "--report", "report.html", "all", "sweep", "...")
    assert _snakemake_arguments(line) == {"targets": ["all", "sweep"], "forcerun": [],
                                          "profiles": ["workflow/profiles/slurm"], "config": []}
