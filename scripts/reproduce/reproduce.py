#!/usr/bin/env python3
"""Reproduction studies: run a protocol of (task, method, seed) launches, resumably, and
generate the results table and curves from the per-run CSVs alone.

  scripts/reproduce.sh STUDY [TASK|all] [--seeds N | --seed S] [--steps N] [--methods A,B] [--commit]
  scripts/reproduce.sh STUDY --report-only

A study is a folder results/STUDY/ with
  protocol.tsv  one row per (task, method): config, env-step budget, evaluation cadence E and
                episodes N, seeds, demonstrations (file and episodes), extra --set overrides
  reference.tsv optional: per task, the published figures drawn and tabled beside the runs
A row whose config trains a supervised imitator (algorithm bc) never acts in the environment: it
runs to its learner.max_iterations, its evaluator scores every published policy, and the report
draws its final level as a line. Each finished run leaves results/STUDY/TASK/METHOD-sSEED.csv (one row per evaluation:
env_steps, wall_s, eval_return, eval_success, eval_sparse_return, policy_version, eval_episodes),
extracted from the run's stats record (runs/NAME/stats.csv: the evaluator's rounds, at the fixed
cadence evaluator.every_env_steps = E). A run cut short (Ctrl-C, a crash, a lost session) is
resumed from its checkpoints (scripts/launch_cluster.sh --resume) the next time. After every run
results/STUDY/README.md and one PNG per task are regenerated (report.py).

Exit codes: 0 done, 1 a run failed, 2 usage or a bad protocol file, 130 interrupted.
"""
import argparse
import csv
import os
import shlex
import signal
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(Path(__file__).resolve().parent))
import report  # noqa: E402  (same folder)

PROTOCOL_COLUMNS = ["task", "method", "config", "steps", "eval_every", "eval_episodes", "seeds",
                    "demos", "demo_episodes", "sets"]


# Algorithms that learn from the demonstrations alone (no env steps, no step budget).
IMITATORS = {"bc"}


class ProtocolError(Exception):
    pass


def algorithm_of(config, sets):
    """The run's algorithm: the last algorithm=X of the row's overrides, else the config's
    top-level 'algorithm:' line."""
    for s in reversed(sets):
        if s.startswith("algorithm="):
            return s.split("=", 1)[1]
    with open(config, encoding="utf-8") as f:
        for line in f:
            if line.startswith("algorithm:"):
                return line.split(":", 1)[1].split("#")[0].strip()
    return ""


def read_protocol(path):
    """The protocol rows; ProtocolError naming the file, line and field on bad input."""
    if not path.exists():
        raise ProtocolError(f"{path}: no such protocol file")
    rows = []
    with open(path, encoding="utf-8") as f:
        lines = [(i + 1, l) for i, l in enumerate(f) if l.strip() and not l.startswith("#")]
    if not lines:
        raise ProtocolError(f"{path}: empty")
    header = lines[0][1].rstrip("\n").split("\t")
    if header != PROTOCOL_COLUMNS:
        raise ProtocolError(f"{path}: line {lines[0][0]}: expected the columns "
                            f"{' '.join(PROTOCOL_COLUMNS)} (tab-separated), got {' '.join(header)}")
    for line_no, line in lines[1:]:
        cells = line.rstrip("\n").split("\t")
        if len(cells) != len(header):
            raise ProtocolError(f"{path}: line {line_no}: {len(cells)} cells, expected {len(header)}")
        row = dict(zip(header, cells))
        for key in ("steps", "eval_every", "eval_episodes", "seeds", "demo_episodes"):
            try:
                row[key] = int(row[key])
                if row[key] < 0 or (key != "demo_episodes" and row[key] == 0):
                    raise ValueError
            except ValueError:
                raise ProtocolError(f"{path}: line {line_no}, field '{key}': not a positive "
                                    f"integer: '{cells[header.index(key)]}'") from None
        if not (ROOT / row["config"]).exists():
            raise ProtocolError(f"{path}: line {line_no}, field 'config': no file {row['config']}")
        if row["demos"] != "-" and not (ROOT / row["demos"]).exists():
            raise ProtocolError(f"{path}: line {line_no}, field 'demos': no file {row['demos']}")
        row["sets"] = [] if row["sets"] in ("", "-") else row["sets"].split()
        row["imitator"] = algorithm_of(ROOT / row["config"], row["sets"]) in IMITATORS
        row["line"] = line_no
        rows.append(row)
    return rows


def run_name(study, row, seed):
    return f"{study}-{row['task']}-{row['method']}-s{seed}"


def result_path(out, row, seed):
    return out / row["task"] / f"{row['method']}-s{seed}.csv"


def evaluations_of(run_dir):
    """The evaluator's rounds from every stats record of a run (a restarted monitor starts a new
    file; a resumed run appends to the first), one per evaluated policy version, by env steps."""
    by_version = {}
    # Each monitor counts wall_s from its own start, and a resumed run's monitor appends to the
    # first record: where wall_s goes back, the clock goes on from the last reading before
    # (wall clock of the run's launches, without the time between them). Not handled: a run
    # that was resumed after its monitor had been restarted (stats.csv.N) is read in file order,
    # so that launch's later rounds come after the resumed ones.
    def suffix(path):
        tail = path.name[len("stats.csv"):].lstrip(".")
        return int(tail) if tail.isdigit() else -1
    offset, last_raw, last_wall = 0.0, None, 0.0
    for record in sorted(run_dir.glob("stats.csv*"), key=suffix):
        with open(record, encoding="utf-8") as f:
            for r in csv.DictReader(f):
                try:
                    raw = float(r["wall_s"])
                except (TypeError, ValueError):  # a line cut short by a kill
                    continue
                if last_raw is not None and raw < last_raw:
                    offset = last_wall
                last_raw, last_wall = raw, raw + offset
                if r["topic"] != "actor" or not r["sender"].startswith("evaluator"):
                    continue
                key = (r["sender"], r["incarnation"], r["seq"])
                by_version.setdefault(key, {"wall_s": last_wall})[r["field"]] = r["value"]
    rounds = {}
    for fields in by_version.values():
        if fields.get("evaluation") != "1" or "weights_env_steps" not in fields:
            continue
        version = int(float(fields["policy_version"]))
        rounds[version] = {
            "env_steps": int(float(fields["weights_env_steps"])),
            "wall_s": fields["wall_s"],
            "eval_return": float(fields["mean_dense_return"]),
            "eval_success": float(fields.get("success_rate", 0)),
            "eval_sparse_return": float(fields["mean_sparse_return"]),
            "policy_version": version,
        }
    out = sorted(rounds.values(), key=lambda r: (r["env_steps"], r["policy_version"]))
    for i, r in enumerate(out):
        r["eval_episodes"] = i + 1  # rounds so far (the plot skips rows before the first)
    return out


def at_cadence(rounds, every):
    """The first evaluation in each interval [kE, (k+1)E) of env steps: what the evaluator does
    by itself, and what stays true when a resumed evaluator evaluates the restored weights at
    once (a second round in an interval that already has one is dropped)."""
    kept, seen = [], set()
    for r in rounds:
        k = r["env_steps"] // every
        if k not in seen:
            seen.add(k)
            kept.append(r)
    for i, r in enumerate(kept):
        r["eval_episodes"] = i + 1
    return kept


def write_result(path, rounds):
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".csv.tmp")
    cols = ["env_steps", "wall_s", "eval_return", "eval_success", "eval_sparse_return",
            "policy_version", "eval_episodes"]
    with open(tmp, "w", encoding="utf-8", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        for r in rounds:
            w.writerow({c: r[c] for c in cols})
    os.replace(tmp, path)  # a result file exists only once its run has finished


def launch(study, row, seed, steps, launcher_args):
    name = run_name(study, row, seed)
    run_dir = ROOT / "runs" / name
    common = ["--no-setup", "--quiet", "--no-video"]
    if not row["imitator"]:
        common += ["--steps", str(steps)]
    if (run_dir / "checkpoints").is_dir() and any((run_dir / "checkpoints").iterdir()):
        cmd = ["scripts/launch_cluster.sh", "--resume", f"runs/{name}"] + common
        how = "resuming"
    else:
        every = 0 if row["imitator"] else row["eval_every"]  # an imitator: every new policy
        sets = [f"run.seed={seed}", f"evaluator.every_env_steps={every}",
                f"evaluator.episodes={row['eval_episodes']}", "budget.wall_s=0",
                "budget.target.metric="] + row["sets"]
        if row["demos"] != "-":
            sets += [f"demos.path={row['demos']}", f"demos.episodes={row['demo_episodes']}"]
        cmd = ["scripts/launch_cluster.sh", "--config", row["config"], "--name", name] + common
        for s in sets:
            cmd += ["--set", s]
        how = "starting"
    cmd += launcher_args
    print(f"reproduce: {how} {name}: {' '.join(shlex.quote(c) for c in cmd)}", flush=True)
    log = ROOT / "runs" / f"{name}.launch.log"
    log.parent.mkdir(parents=True, exist_ok=True)
    start = log.stat().st_size if log.exists() else 0  # earlier attempts' lines stay above
    with open(log, "a", encoding="utf-8") as f:
        proc = subprocess.Popen(cmd, cwd=ROOT, stdout=f, stderr=subprocess.STDOUT)
        try:
            code = proc.wait()
        except KeyboardInterrupt:
            # SIGTERM, not SIGINT: a launcher started in the background ignores SIGINT.
            proc.send_signal(signal.SIGTERM)  # it checkpoints and stops
            proc.wait()
            raise
    with open(log, "rb") as f:
        f.seek(start)
        tail = f.read().decode("utf-8", errors="replace").splitlines()[-40:]
    result = next((l for l in reversed(tail) if l.startswith("RESULT launch")), "")  # this attempt's
    return code, result, run_dir, log


def interrupt(signum, frame):
    raise KeyboardInterrupt


def main():
    signal.signal(signal.SIGTERM, interrupt)  # as Ctrl-C: the running launch checkpoints first
    p = argparse.ArgumentParser(
        prog="scripts/reproduce.sh",
        description="Run a reproduction study (results/STUDY/protocol.tsv) resumably and "
                    "regenerate its table and curves from the per-run CSVs.")
    p.add_argument("study", help="folder under results/ (e.g. pofd, ddpgfd)")
    p.add_argument("task", nargs="?", default="all", help="one task of the protocol, or all")
    p.add_argument("--seeds", type=int, help="seeds per (task, method) (default: the protocol's)")
    p.add_argument("--seed", type=int,
                   help="only this seed (e.g. to split one row's seeds over parallel queues)")
    p.add_argument("--steps", type=int,
                   help="env-step budget of every run (default: the protocol's; runs of another "
                        "budget are named <method>-<N>steps, which the table leaves out)")
    p.add_argument("--methods", help="comma-separated methods (default: all of the protocol)")
    p.add_argument("--out", help="results folder (default: results/STUDY)")
    p.add_argument("--protocol", help="protocol file (default: <out>/protocol.tsv)")
    p.add_argument("--report-only", action="store_true", help="only regenerate the report")
    p.add_argument("--dry-run", action="store_true", help="print what would run")
    p.add_argument("--commit", action="store_true",
                   help="git-commit each finished run's CSV and the regenerated report")
    p.add_argument("--launcher-arg", action="append", default=[],
                   help="extra argument for scripts/launch_cluster.sh (repeatable)")
    a = p.parse_args()
    out = Path(a.out) if a.out else ROOT / "results" / a.study
    protocol = Path(a.protocol) if a.protocol else out / "protocol.tsv"
    try:
        rows = read_protocol(protocol)
    except ProtocolError as e:
        print(f"reproduce: {e}", file=sys.stderr)
        return 2
    tasks = sorted({r["task"] for r in rows})
    if a.task != "all" and a.task not in tasks:
        print(f"reproduce: {protocol}: no task '{a.task}' (have: {', '.join(tasks)})", file=sys.stderr)
        return 2
    methods = a.methods.split(",") if a.methods else None
    plan = []
    for row in rows:
        if a.task != "all" and row["task"] != a.task:
            continue
        if methods and row["method"] not in methods:
            continue
        if a.steps and not row["imitator"] and a.steps != row["steps"]:
            # Not the protocol's budget: its own runs and CSVs, never taken for the protocol's.
            row = dict(row, method=f"{row['method']}-{a.steps}steps", steps=a.steps)
        for seed in range(1, (a.seeds or row["seeds"]) + 1):
            if a.seed is None or seed == a.seed:
                plan.append((row, seed))
    if not a.report_only:
        todo = [(r, s) for r, s in plan if not result_path(out, r, s).exists()]
        print(f"reproduce: {a.study}: {len(plan)} runs in the protocol, {len(plan) - len(todo)} "
              f"done, {len(todo)} to run", flush=True)
        for i, (row, seed) in enumerate(todo):
            steps = row["steps"]
            if a.dry_run:
                print(f"  {run_name(a.study, row, seed)}: {steps} env steps")
                continue
            try:
                code, result, run_dir, log = launch(a.study, row, seed, steps, a.launcher_arg)
            except KeyboardInterrupt:
                print("reproduce: interrupted; the run resumes from its checkpoints next time")
                return 130
            finished = ("the learner finished" if row["imitator"] else "step budget reached")
            if code != 0 or finished not in result:
                print(f"reproduce: {run_dir.name} did not finish its budget (exit {code}; "
                      f"{result or 'no RESULT line'}); see {log}", file=sys.stderr)
                return 1 if code != 130 else 130
            if row["imitator"]:
                rounds = evaluations_of(run_dir)  # all at 0 env steps, in policy order
                rounds.sort(key=lambda r: r["policy_version"])
                for k, r in enumerate(rounds):
                    r["eval_episodes"] = k + 1
            else:
                # The launcher stops within a second of the budget; every run is cut at it exactly.
                rounds = at_cadence([r for r in evaluations_of(run_dir) if r["env_steps"] <= steps],
                                    row["eval_every"])
            if not rounds:
                print(f"reproduce: {run_dir.name}: no evaluation rounds in its stats record",
                      file=sys.stderr)
                return 1
            path = result_path(out, row, seed)
            write_result(path, rounds)
            print(f"reproduce: [{i + 1}/{len(todo)}] {path.relative_to(ROOT) if path.is_relative_to(ROOT) else path}: "
                  f"{len(rounds)} evaluations, last return {rounds[-1]['eval_return']:.2f} at "
                  f"{rounds[-1]['env_steps']} env steps", flush=True)
            report.write_report(a.study, out, rows)
            if a.commit:
                subprocess.run(["git", "add", str(path), str(out / "README.md")] +
                               [str(p) for p in out.glob("*.png")], cwd=ROOT, check=False)
                subprocess.run(["git", "commit", "-q", "-m",
                                f"results/{a.study}: {row['task']} {row['method']} seed {seed}"],
                               cwd=ROOT, check=False)
    if not a.dry_run:
        report.write_report(a.study, out, rows)
        print(f"reproduce: wrote {out / 'README.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
