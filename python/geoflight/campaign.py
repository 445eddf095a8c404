"""Campaigns: many flights of a scenario over a grid of overrides and a set of seeds, on this
machine's cores or on a Dask cluster, with one results table and a report (docs/campaigns.md).

    python -m geoflight.campaign data/campaigns/generated_cities.yaml --out out/cities
    python -m geoflight.campaign FILE --out DIR --scheduler tcp://host:8786

Every flight is the base scenario loaded with one dict of overrides (the keys and checks of
uav_sim --set) and flown by the C++ runner; a flight's identity is a hash of those overrides,
so running the same command again skips the flights already recorded in DIR/flights.jsonl.
"""

import argparse
import concurrent.futures
import csv
import hashlib
import itertools
import json
import math
import os
import sys
import time

import yaml

__all__ = ["CampaignError", "Campaign", "load_campaign", "run_campaign", "main"]

_TOP_KEYS = ("name", "scenario", "set", "grid", "seeds", "repetitions", "keep")
_KEEP_KEYS = ("failed_scenarios", "failed_logs")


class CampaignError(ValueError):
    """A bad campaign file: the message names the file, line, column and key."""


class _Reader:
    """Values of the campaign file with the position of every key, for messages."""

    def __init__(self, path, text):
        self.path = path
        try:
            self.root = yaml.compose(text, Loader=yaml.SafeLoader)
        except yaml.YAMLError as e:
            mark = getattr(e, "problem_mark", None)
            at = f":{mark.line + 1}:{mark.column + 1}" if mark else ""
            raise CampaignError(f"{path}{at}: not valid YAML: {getattr(e, 'problem', e)}") from None
        if self.root is None or not isinstance(self.root, yaml.MappingNode):
            raise CampaignError(f"{path}:1:1: expected a mapping of keys at the top level")

    def where(self, node):
        return f"{self.path}:{node.start_mark.line + 1}:{node.start_mark.column + 1}"

    def fail(self, node, key, expected):
        got = self.value(node)
        raise CampaignError(f"{self.where(node)}: key '{key}': expected {expected}, got {json.dumps(got)}")

    @staticmethod
    def value(node):
        return yaml.SafeLoader("").construct_document(node) if node is not None else None

    def pairs(self, node, key, expected):
        """(name, value node) of a mapping of scenario keys, or `expected` is what it was not."""
        if not isinstance(node, yaml.MappingNode):
            self.fail(node, key, expected)
        return [(k.value, v) for k, v in node.value]

    def mapping(self, node, key, allowed):
        if not isinstance(node, yaml.MappingNode):
            self.fail(node, key, "a mapping of keys")
        out = {}
        for knode, vnode in node.value:
            name = knode.value
            full = f"{key}.{name}" if key else name
            if allowed is not None and name not in allowed:
                raise CampaignError(f"{self.where(knode)}: key '{full}': unknown key, expected one of: "
                                    f"{', '.join(allowed)} (docs/campaigns.md lists every key)")
            if name in out:
                raise CampaignError(f"{self.where(knode)}: key '{full}': given twice")
            out[name] = vnode
        return out


class Campaign:
    """A campaign file, read and checked: what to fly (`flights()`) and what to keep."""

    def __init__(self, path, name, scenarios, common, grid, seeds, repetitions, keep):
        # scenarios: (as the file writes it, the path to load) of each base scenario.
        self.path, self.name, self.scenarios = path, name, scenarios
        self.common, self.grid, self.seeds, self.repetitions, self.keep = common, grid, seeds, repetitions, keep

    def flights(self):
        """Every flight: (flight_id, configuration, draw, overrides, scenario path), in a fixed
        order. With several base scenarios, the configuration names its scenario as written."""
        grid_keys, seed_keys = list(self.grid), list(self.seeds)
        out = []
        for written, path in self.scenarios:
            for combo in itertools.product(*(self.grid[k] for k in grid_keys)):
                configuration = dict(zip(grid_keys, combo))
                if len(self.scenarios) > 1:
                    configuration = {"scenario": written, **configuration}
                for draw_values in itertools.product(*(self.seeds[k] for k in seed_keys)):
                    for rep in range(1, self.repetitions + 1):
                        draw = dict(zip(seed_keys, draw_values))
                        if self.repetitions > 1:
                            draw["simulator.seed"] = rep
                        overrides = {**self.common, **dict(zip(grid_keys, combo)), **draw}
                        out.append((flight_id(written, overrides), configuration, draw, overrides, path))
        return out


def flight_id(scenario, overrides):
    """16 hex digits of SHA-1 over the base scenario (as the campaign file writes it) and the
    overrides, as canonical JSON: the same flight has the same id in every run, on every machine."""
    text = json.dumps({"scenario": scenario, "overrides": overrides}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha1(text.encode()).hexdigest()[:16]


def _resolve_scenario(value, campaign_path):
    # A path relative to the campaign file, else a bare name from the data directory (as uav_sim).
    here = os.path.join(os.path.dirname(os.path.abspath(campaign_path)), value)
    return os.path.abspath(here) if os.path.exists(here) else value


def load_campaign(path):
    """Reads and checks a campaign file; raises CampaignError naming the file, line, column and
    key. Every configuration's overrides are loaded once, so a bad --set key fails here, before
    any flight."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise CampaignError(f"{path}: cannot open the campaign file ({e.strerror})") from None
    r = _Reader(path, text)
    top = r.mapping(r.root, "", _TOP_KEYS)
    if "scenario" not in top:
        raise CampaignError(f"{path}:1:1: key 'scenario': expected the base scenario file (required)")
    written = r.value(top["scenario"])
    written = [written] if isinstance(written, str) else written
    if not isinstance(written, list) or not written or not all(isinstance(x, str) and x for x in written) or len(
            set(written)) != len(written):
        r.fail(top["scenario"], "scenario", "a scenario file name, or a list of different ones")
    name = r.value(top["name"]) if "name" in top else os.path.splitext(os.path.basename(path))[0]
    if not isinstance(name, str):
        r.fail(top["name"], "name", "a string")

    def section(name, expected):  # an optional mapping of scenario keys
        return r.pairs(top[name], name, expected) if name in top else []

    def whole(x):
        return isinstance(x, int) and not isinstance(x, bool) and x >= 0

    common = {k: r.value(v) for k, v in section("set", "a mapping of scenario keys to values")}
    grid = {}
    for k, vnode in section("grid", "a mapping of scenario keys to lists of values"):
        values = r.value(vnode)
        if not isinstance(vnode, yaml.SequenceNode) or not values:
            r.fail(vnode, f"grid.{k}", "a non-empty list of values")
        grid[k] = values
    seeds = {}
    for k, vnode in section("seeds", "a mapping of seed keys to {first, count} or a list of integers"):
        v = r.value(vnode)
        if isinstance(v, list) and v and all(whole(x) for x in v):
            seeds[k] = v
        elif isinstance(v, dict) and set(v) == {"first", "count"} and all(whole(x) for x in v.values()) and v["count"]:
            seeds[k] = list(range(v["first"], v["first"] + v["count"]))
        else:
            r.fail(vnode, f"seeds.{k}", "{first: N, count: M} (M > 0) or a list of integers >= 0")
    repetitions = 1
    if "repetitions" in top:
        repetitions = r.value(top["repetitions"])
        if not isinstance(repetitions, int) or isinstance(repetitions, bool) or not 1 <= repetitions <= 100000:
            r.fail(top["repetitions"], "repetitions", "a whole number in [1, 100000]")
    keep = {"failed_scenarios": True, "failed_logs": True}
    if "keep" in top:
        for k, vnode in r.mapping(top["keep"], "keep", _KEEP_KEYS).items():
            v = r.value(vnode)
            if not isinstance(v, bool):
                r.fail(vnode, f"keep.{k}", "true or false")
            keep[k] = v
    for k in seeds:
        if k in grid or k in common:
            r.fail(top["seeds"], f"seeds.{k}", "a key that grid and set do not also give")
    if repetitions > 1 and "simulator.seed" in {**grid, **seeds, **common}:
        r.fail(top["repetitions"], "repetitions", "1 when simulator.seed is set elsewhere (repetitions set it)")

    c = Campaign(os.path.abspath(path), name, [(w, _resolve_scenario(w, path)) for w in written], common, grid,
                 seeds, repetitions, keep)
    # Each configuration (and the first draw) loads: a bad key or value is a campaign error now.
    import geoflight

    first_draw = {k: v[0] for k, v in seeds.items()}
    for (_, scenario), combo in itertools.product(c.scenarios, itertools.product(*grid.values())):
        overrides = {**common, **dict(zip(grid, combo)), **first_draw}
        try:
            geoflight.load_scenario(scenario, overrides)
        except geoflight.ScenarioError as e:
            node = top.get("grid") or top.get("set") or top.get("seeds") or top["scenario"]
            raise CampaignError(f"{r.where(node)}: a flight of this campaign does not load: {e}") from None
    return c


def fly_one(scenario, overrides, keep):
    """One flight (on this machine or a Dask worker): the summary, and for a failure the files
    that replay it."""
    import geoflight

    try:
        sc = geoflight.load_scenario(scenario, overrides)
        # The campaign keeps every core busy with flights: a log thread per flight would only
        # compete with them for the cores (docs/python.md).
        flight = sc.run(log_thread=False)
    except Exception as e:  # a flight that cannot be set up is a result too, not a lost task
        return {"error": f"{type(e).__name__}: {e}", "summary": {}}
    out = {"summary": flight.summary}
    if flight.summary.get("status") != "success":
        if keep.get("failed_scenarios", True):
            out["scenario_yaml"] = sc.resolved_yaml
        if keep.get("failed_logs", True):
            out["log_csv"] = flight.log_csv
    return out


class _Store:
    """DIR/flights.jsonl: one line per recorded flight, appended and synced as each ends, so that
    an interrupted campaign loses only the flights in the air, and none is recorded twice."""

    def __init__(self, out_dir):
        self.path = os.path.join(out_dir, "flights.jsonl")
        self.records = {}
        if os.path.exists(self.path):
            # A last line cut short by a crash is dropped (that flight runs again), so that the next
            # record starts on a line of its own.
            with open(self.path, "rb+") as f:
                data = f.read()
                end = data.rfind(b"\n") + 1
                if end != len(data):
                    f.truncate(end)
            with open(self.path, encoding="utf-8") as f:
                for line in f:
                    try:
                        rec = json.loads(line)
                    except json.JSONDecodeError:
                        continue  # not a record (edited by hand?): its flight runs again
                    self.records.setdefault(rec["flight_id"], rec)
        self._f = open(self.path, "a", encoding="utf-8")

    def add(self, rec):
        if rec["flight_id"] in self.records:
            return False
        self._f.write(json.dumps(rec, sort_keys=True) + "\n")
        self._f.flush()
        os.fsync(self._f.fileno())
        self.records[rec["flight_id"]] = rec
        return True

    def close(self):
        self._f.close()


def _label(configuration, campaign):
    """'k_a=0.5, eta0_m=2.5': the grid values in the campaign file's order, after the base
    scenario's name when there are several."""
    values = ", ".join(f"{k.split('.')[-1]}={json.dumps(configuration[k])}" for k in campaign.grid if k in configuration)
    if "scenario" in configuration:
        stem = os.path.splitext(os.path.basename(configuration["scenario"]))[0]
        return f"{stem}: {values}" if values else stem
    return values or "base"


def _progress(done, total, failed, started, stream):
    el = time.monotonic() - started
    frac = done / total if total else 1.0
    left = el / done * (total - done) if done else float("nan")
    eta = f"{left:5.0f} s" if math.isfinite(left) else "    ? s"
    bar = "=" * int(30 * frac)
    stream.write(f"\r[{bar:<30}] {done}/{total} flights  {failed} failed  ETA {eta}")
    if done == total:
        stream.write("\n")
    stream.flush()


def run_campaign(campaign, out_dir, scheduler=None, workers=None, progress=True, stream=sys.stderr):
    """Flies every flight of `campaign` not yet recorded in out_dir, then writes the table and the
    report. Local threads by default (each flight releases the GIL), or the Dask scheduler at
    `scheduler`. Returns the list of records, in the campaign's order."""
    os.makedirs(out_dir, exist_ok=True)
    store = _Store(out_dir)
    flights = campaign.flights()
    todo = [f for f in flights if f[0] not in store.records]
    total, started = len(flights), time.monotonic()
    failed = sum(1 for r in store.records.values() if not _success(r))
    done = len(flights) - len(todo)

    def record(fid, configuration, draw, result):
        nonlocal done, failed
        rec = {"flight_id": fid, "configuration": configuration, "draw": draw, "summary": result["summary"],
               "error": result.get("error")}
        if store.add(rec):
            done += 1
            if not _success(rec):
                failed += 1
                _keep_failure(out_dir, fid, result)
        if progress:
            _progress(done, total, failed, started, stream)

    by_id = {f[0]: f for f in todo}
    # The flight function by its module's name, also when this file runs as __main__, so that
    # Dask workers import it rather than receive a copy.
    from geoflight.campaign import fly_one as fly
    try:
        if scheduler:
            from dask.distributed import Client, as_completed

            with Client(scheduler) as client:
                futures = [client.submit(fly, f[4], f[3], campaign.keep, key=f"flight-{f[0]}",
                                         pure=False, retries=0) for f in todo]
                for fut in as_completed(futures):
                    fid = fut.key.split("-", 1)[1]
                    _, configuration, draw, _, _ = by_id[fid]
                    record(fid, configuration, draw, fut.result())
        else:
            n = workers or os.cpu_count() or 1
            with concurrent.futures.ThreadPoolExecutor(max_workers=n) as pool:
                futures = {pool.submit(fly, f[4], f[3], campaign.keep): f for f in todo}
                for fut in concurrent.futures.as_completed(futures):
                    fid, configuration, draw, _, _ = futures[fut]
                    record(fid, configuration, draw, fut.result())
    finally:
        store.close()
    records = [store.records[f[0]] for f in flights if f[0] in store.records]
    wall_s = time.monotonic() - started
    write_table(records, campaign, out_dir)
    write_report(records, campaign, out_dir, wall_s=wall_s, flown=len(todo))
    return records


def _success(rec):
    return rec.get("error") is None and rec["summary"].get("status") == "success"


def _keep_failure(out_dir, fid, result):
    d = os.path.join(out_dir, "failures", fid)
    os.makedirs(d, exist_ok=True)
    for name, key in (("scenario.yaml", "scenario_yaml"), ("log.csv", "log_csv")):
        if result.get(key):
            with open(os.path.join(d, name), "w", encoding="utf-8") as f:
                f.write(result[key])
    with open(os.path.join(d, "summary.json"), "w", encoding="utf-8") as f:
        json.dump(result.get("summary") or {"error": result.get("error")}, f, indent=2)


def rows(records, campaign):
    """One dict per flight: id, configuration label, the grid and seed values, error, and every
    summary key."""
    summary_keys = []
    for rec in records:
        for k in rec["summary"]:
            if k not in summary_keys:
                summary_keys.append(k)
    out = []
    for rec in records:
        row = {"flight_id": rec["flight_id"], "configuration": _label(rec["configuration"], campaign),
               "base_scenario": rec["configuration"].get("scenario", campaign.scenarios[0][0])}
        for k in campaign.grid:
            v = rec["configuration"].get(k)
            row[k] = v if isinstance(v, (int, float, str, bool)) or v is None else json.dumps(v)
        for k, v in rec["draw"].items():
            row[k] = v
        row["error"] = rec.get("error")
        for k in summary_keys:
            row[k] = rec["summary"].get(k)
        out.append(row)
    return out


def write_table(records, campaign, out_dir):
    """DIR/results.csv, and DIR/results.parquet when pyarrow is installed."""
    table = rows(records, campaign)
    columns = list(table[0]) if table else ["flight_id"]
    for row in table:
        for k in row:
            if k not in columns:
                columns.append(k)
    tmp = os.path.join(out_dir, "results.csv.part")
    with open(tmp, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=columns)
        w.writeheader()
        for row in table:
            w.writerow({k: ("" if row.get(k) is None else row.get(k)) for k in columns})
    os.replace(tmp, os.path.join(out_dir, "results.csv"))
    try:
        import pyarrow
        import pyarrow.parquet
    except ImportError:
        return
    pyarrow.parquet.write_table(pyarrow.Table.from_pylist(table), os.path.join(out_dir, "results.parquet"))


def wilson(successes, n, z=1.959963984540054):
    """The 95 % Wilson score interval of a success rate."""
    if n == 0:
        return (float("nan"), float("nan"))
    p = successes / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    # At 0 or n successes the interval reaches 0 or 1 exactly (rounding would leave it a hair off).
    return (0.0 if successes == 0 else max(0.0, c - h), 1.0 if successes == n else min(1.0, c + h))


def _median(xs):
    xs = sorted(x for x in xs if x is not None)
    if not xs:
        return None
    m = len(xs) // 2
    return xs[m] if len(xs) % 2 else 0.5 * (xs[m - 1] + xs[m])


def write_report(records, campaign, out_dir, wall_s=None, flown=None):
    """DIR/report.md with PNG plots: success rate and its 95 % interval per configuration,
    clearance and time-to-goal distributions, the failure classes and where their files are."""
    groups = {}
    for rec in records:
        groups.setdefault(_label(rec["configuration"], campaign), []).append(rec)
    lines = [f"# Campaign {campaign.name}", "",
             f"Base scenario {', '.join(f'`{w}`' for w, _ in campaign.scenarios)}; {len(records)} flights in "
             f"{len(groups)} configuration(s)."]
    if wall_s is not None and flown:
        lines.append(f"This run flew {flown} of them in {wall_s:.1f} s ({3600 * flown / wall_s:.0f} flights per hour).")
    lines += ["", "| configuration | flights | successes | success rate | 95 % interval | median min clearance (m) |"
              " median time to goal (s) |", "|---|---|---|---|---|---|---|"]
    stats = []
    for label, recs in groups.items():
        s = sum(_success(r) for r in recs)
        lo, hi = wilson(s, len(recs))
        clear = _median(r["summary"].get("min_clearance_m") for r in recs)
        ttg = _median(r["summary"].get("time_to_goal_s") for r in recs if _success(r))
        stats.append((label, len(recs), s, lo, hi))
        lines.append(f"| {label} | {len(recs)} | {s} | {s / len(recs):.3f} | [{lo:.3f}, {hi:.3f}] | "
                     f"{'-' if clear is None else f'{clear:.3f}'} | {'-' if ttg is None else f'{ttg:.1f}'} |")
    classes = {}
    for rec in records:
        if not _success(rec):
            cls = "error" if rec.get("error") else rec["summary"].get("status", "unknown")
            classes.setdefault(cls, []).append(rec["flight_id"])
    lines += ["", "## Failures", ""]
    if not classes:
        lines.append("None.")
    else:
        lines += ["| class | flights | examples (replay: `uav_sim -s failures/<id>/scenario.yaml`) |", "|---|---|---|"]
        for cls, ids in sorted(classes.items()):
            lines.append(f"| {cls} | {len(ids)} | {', '.join(f'`{i}`' for i in ids[:5])} |")
    plots = _plots(records, groups, stats, out_dir)
    if plots:
        lines += ["", "## Plots", ""] + [f"![{p}]({p})" for p in plots]
    else:
        lines += ["", "(No plots: matplotlib is not installed.)"]
    tmp = os.path.join(out_dir, "report.md.part")
    with open(tmp, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, os.path.join(out_dir, "report.md"))


def _plots(records, groups, stats, out_dir):
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return []
    written = []
    fig, ax = plt.subplots(figsize=(max(6, 0.9 * len(stats) + 2), 4))
    x = range(len(stats))
    rates = [s / n for _, n, s, _, _ in stats]
    err = [[max(0.0, r - lo) for r, (_, _, _, lo, _) in zip(rates, stats)],
           [max(0.0, hi - r) for r, (_, _, _, _, hi) in zip(rates, stats)]]
    ax.bar(x, rates, color="#4c72b0")
    ax.errorbar(x, rates, yerr=err, fmt="none", ecolor="black", capsize=4)
    ax.set_xticks(list(x))
    ax.set_xticklabels([label for label, *_ in stats], rotation=30, ha="right", fontsize=8)
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("success rate (95 % Wilson interval)")
    ax.set_title("success rate per configuration")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "success_rate.png"), dpi=110)
    plt.close(fig)
    written.append("success_rate.png")
    for key, name, unit in (("min_clearance_m", "clearance.png", "minimum clearance (m)"),
                            ("time_to_goal_s", "time_to_goal.png", "time to the last goal (s)")):
        data = [[r["summary"].get(key) for r in recs if r["summary"].get(key) is not None] for recs in groups.values()]
        if not any(data):
            continue
        fig, ax = plt.subplots(figsize=(max(6, 0.9 * len(groups) + 2), 4))
        keep = [(label, d) for label, d in zip(groups, data) if d]
        what = unit.split(" (")[0]
        if len(keep) == 1:  # one configuration: its distribution
            ax.hist(keep[0][1], bins=min(40, max(5, len(keep[0][1]) // 3)), color="#4c72b0", edgecolor="white")
            ax.set_xlabel(unit)
            ax.set_ylabel("flights")
            ax.set_title(f"{what}, {len(keep[0][1])} flights ({keep[0][0]})")
        else:
            ax.boxplot([d for _, d in keep], showfliers=True)
            ax.set_xticks(range(1, len(keep) + 1))
            ax.set_xticklabels([label for label, _ in keep], rotation=30, ha="right", fontsize=8)
            ax.set_ylabel(unit)
            ax.set_title(f"{what} per configuration, {sum(len(d) for _, d in keep)} flights")
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, name), dpi=110)
        plt.close(fig)
        written.append(name)
    return written


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m geoflight.campaign", description=__doc__.split("\n\n")[0])
    p.add_argument("campaign", help="campaign file (docs/campaigns.md)")
    p.add_argument("--out", required=True, help="output directory: flights.jsonl, results.csv/.parquet, report.md")
    p.add_argument("--scheduler", help="address of a running Dask scheduler (default: this machine's cores)")
    p.add_argument("--workers", type=int, help="local flights at once (default: the number of cores)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    a = p.parse_args(argv)
    try:
        c = load_campaign(a.campaign)
    except CampaignError as e:
        print(f"geoflight.campaign: {e}", file=sys.stderr)
        return 2
    records = run_campaign(c, a.out, scheduler=a.scheduler, workers=a.workers, progress=not a.quiet)
    ok = sum(_success(r) for r in records)
    print(f"{c.name}: {ok}/{len(records)} flights succeeded; table {os.path.join(a.out, 'results.csv')}, "
          f"report {os.path.join(a.out, 'report.md')}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
