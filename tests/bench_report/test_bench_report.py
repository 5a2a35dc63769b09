#!/usr/bin/python3
"""Checks scripts/bench-report on the fixture folders beside this file (ctest runs it).

    test_bench_report.py CASE SCRIPT OUT

CASE is one of the functions below (flags_slowdowns, equal_runs_pass, missing_run_folder,
partial_run); SCRIPT is scripts/bench-report; OUT a scratch folder for the reports.
The fixtures: run/ against baseline/ has BM_SelectPatch 20% slower (flagged),
BM_Parameterize 5% slower (in another time unit; not flagged), BM_Deform 20% faster,
BM_Stitch only in the run, BM_PeerBoolean/faces:N/iterations:8/real_time in the baseline
against .../iterations:10/real_time in the run (the same benchmarks), and
BM_DistrictRun/buildings:12/threads:1 with 3 repetitions whose median equals the baseline
(the mean is 23% slower). fusion_series.json holds four
datasets of 12 components.
"""

import shutil
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def run_report(script, *args):
    r = subprocess.run([sys.executable, str(script), *map(str, args)], capture_output=True,
                       text=True, timeout=120)
    return r.returncode, r.stdout, r.stderr


def expect(condition, what, output=""):
    if not condition:
        print(f"FAILED: {what}\n{output}", file=sys.stderr)
        sys.exit(1)


def fresh(folder):
    shutil.rmtree(folder, ignore_errors=True)
    return folder


def section(report, title):
    """The text of the report's `## title` section."""
    start = report.index("## " + title)
    end = report.find("\n## ", start + 1)
    return report[start:end if end >= 0 else len(report)]


def flags_slowdowns(script, out):
    out = fresh(out / "flags_slowdowns")
    code, stdout, stderr = run_report(script, "--run", HERE / "run", "--baseline",
                                      HERE / "baseline", "--out", out)
    log = stdout + stderr
    expect(code == 1, f"exit status 1 for a slow-down, got {code}", log)
    expect("SLOWER bench_fusion BM_SelectPatch: +20.0%" in stdout, "BM_SelectPatch flagged", log)
    expect("BM_Parameterize" not in stdout, "BM_Parameterize (5%) not flagged", log)
    expect("BM_DistrictRun" not in stdout, "the median of the repetitions is compared", log)
    report = (out / "report.md").read_text()
    comparison = section(report, "Comparison with the baseline")
    expect("1 only in the run, 0 only in the baseline" in comparison,
           "benchmarks matched across iterations:N and real_time suffixes", comparison)
    lines = {line.split(" | ")[1]: line for line in comparison.splitlines()
             if line.startswith("| bench_")}
    expect("**SLOWER**" in lines["BM_SelectPatch"], "BM_SelectPatch row says SLOWER", report)
    expect("+5.0%" in lines["BM_Parameterize"] and "| same |" in lines["BM_Parameterize"],
           "BM_Parameterize row: +5.0%, same", report)
    expect("| faster |" in lines["BM_Deform"], "BM_Deform row: faster", report)
    expect("| only in run |" in lines["BM_Stitch"], "BM_Stitch row: only in run", report)
    table3 = section(report, "Table 3")
    for row in ("| Planar building, 100k faces | 12 | 50,123 | 51,234 | 2.12 | 0.0379 |",
                "| City block, 1M faces | 12 | 1,000,456 | 1,012,345 | 2.41 | 0.0414 |"):
        expect(row in table3, f"Table 3 row {row}", table3)
    targets = section(report, "Targets")
    for line in ("median per window component <= 5 ms at 1,000,000 faces: PASS (2.50 ms)",
                 "median ratio 1,000,000 / 10,000 faces <= 1.5: PASS (1.25)",
                 "slope of the series close to zero, Noisy building, 100k faces: PASS "
                 "(0.500 ms per 100 components",
                 ">= 10x faster than the Boolean peer at 10,000 faces: PASS (20.0x)",
                 ">= 10x faster than the Boolean peer at 1,000,000 faces: MISS (5.00x)"):
        expect(line in targets, f"targets line {line}", targets)
    pipeline = section(report, "Pipeline")
    expect("- 12 buildings: 2 threads over 1: 1.90x" in pipeline, "threads speed-up", pipeline)
    expect("| 48 | 2 | 6.20 | 828 | 7.74 | 86.5 |" in pipeline, "pipeline row", pipeline)
    figure = out / "figure15.png"
    expect(figure.is_file(), "figure15.png written")
    data = figure.read_bytes()
    expect(data.startswith(PNG_SIGNATURE), "figure15.png is a PNG")
    expect(len(data) > 20_000, f"figure15.png has a real plot ({len(data)} bytes)")


def equal_runs_pass(script, out):
    out = fresh(out / "equal_runs_pass")
    code, stdout, stderr = run_report(script, "--run", HERE / "baseline", "--baseline",
                                      HERE / "baseline", "--out", out)
    expect(code == 0, f"exit status 0 when the run equals the baseline, got {code}",
           stdout + stderr)
    expect("0 slow-down(s)" in stdout, "no slow-down reported", stdout)


def missing_run_folder(script, out):
    missing = fresh(out / "missing_run_folder") / "no-such-run"
    code, stdout, stderr = run_report(script, "--run", missing, "--baseline", HERE / "baseline",
                                      "--out", out / "missing_run_folder" / "report")
    expect(code == 2, f"exit status 2 for a missing run folder, got {code}", stdout + stderr)
    expect(str(missing) in stderr, "the message names the folder", stderr)
    expect("scripts/bench" in stderr, "the message says what to do", stderr)


def partial_run(script, out):
    """A run with only bench_run.json and no baseline: sections missing, no crash; a
    broken JSON file is bad input naming the file."""
    root = fresh(out / "partial_run")
    run = root / "run"
    run.mkdir(parents=True)
    shutil.copy(HERE / "run" / "bench_run.json", run)
    code, stdout, stderr = run_report(script, "--run", run, "--baseline", HERE / "baseline",
                                      "--out", root / "report")
    report = (root / "report" / "report.md").read_text()
    expect(code == 0, f"exit status 0, got {code}", stdout + stderr)
    expect("only in baseline" in report, "benchmarks only in the baseline listed", report)
    expect("missing: no BM_FusePerComponent" in report, "missing benchmarks said", report)
    expect("Boolean peer: missing" in report, "missing target said", report)
    expect(not (root / "report" / "figure15.png").exists(), "no figure without a series")
    (run / "bench_broken.json").write_text('{"benchmarks": [')
    code, stdout, stderr = run_report(script, "--run", run, "--out", root / "report")
    expect(code == 2, f"exit status 2 for unreadable JSON, got {code}", stdout + stderr)
    expect(str(run / "bench_broken.json") in stderr, "the message names the file", stderr)


if __name__ == "__main__":
    case, script, out = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
    globals()[case](script, out)
    print(f"{case}: ok")
