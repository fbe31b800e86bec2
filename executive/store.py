"""``python -m executive.store``: look into the device store, export, back up, forget.

    python -m executive.store                      # devices, skills, examples, convergence, runs, size
    python -m executive.store export DEVICE --out ex.csv   # or .npz (with the feature vectors)
    python -m executive.store backup copy.sqlite   # SQLite's online backup: one consistent file
    python -m executive.store forget DEVICE --yes  # backs the store up first, then forgets

``--store`` (or ``$HOMESKILLS_STORE``) chooses the file, as for every command.
"""
from __future__ import annotations

import csv
import logging
import sys
import time
from pathlib import Path

import numpy as np

from executive.cli import _ArgumentParser, add_logging_options, guard
from homeskills.errors import ConfigError

__all__ = ["main", "summary", "export", "forget", "disk_size"]

log = logging.getLogger("homeskills.store")

_TABLES = ("examples", "runs", "visits", "pose_convergence", "skill_arrays", "skills", "devices")
_EXPORT_COLUMNS = ("id", "skill", "label", "status", "origin", "x", "y", "z", "frame_id",
                   "pose_id", "stamp", "tag")


def disk_size(path: Path) -> int:
    """Bytes the store takes on disk, its ``-wal`` and ``-shm`` files included."""
    return sum(p.stat().st_size for p in (path, Path(f"{path}-wal"), Path(f"{path}-shm"))
               if p.exists())


def _origins(store, device: str, skill: str) -> dict[str, int]:
    # an aggregate query, so that a store of 10,000 examples is not loaded to count them
    rows = store._read("SELECT origin, count(*) FROM examples WHERE device = ? AND skill = ? "
                       "GROUP BY origin ORDER BY origin", (device, skill))
    return {origin: int(n) for origin, n in rows}


def _when(stamp: float) -> str:
    return time.strftime("%Y-%m-%d %H:%M", time.localtime(stamp)) if stamp else "-"


def summary(store, *, runs: int = 10) -> list[str]:
    """The store as lines: devices with their skills, examples and convergence; recent runs."""
    path = Path(store.path)
    out = [f"store {path}  ({disk_size(path) / 1e6:.2f} MB on disk)"]
    devices = store.devices()
    if not devices:
        return out + ["no devices yet: run the home tour (python -m executive.tour)"]
    out.append("")
    rows = [["DEVICE", "HOME", "KIND", "SKILL", "POS", "NEG", "WRONG", "BY ORIGIN", "POSES",
             "PCA"]]
    for d in devices:
        for skill in d.skills:
            balance = store.label_balance(d.name, skill)
            flags = d.converged.get(skill, ())
            record = store.skill_record(d.name, skill)
            basis = getattr(record, "basis", None) if record is not None else None
            dims = getattr(basis, "n_components", None) or getattr(
                getattr(basis, "components_", None), "shape", (None,))[0]
            origins = ", ".join(f"{o} {n}" for o, n in _origins(store, d.name, skill).items())
            rows.append([d.name, d.home, d.kind, skill, str(balance["positive"]),
                         str(balance["negative"]), str(balance["wrong_state"]), origins or "-",
                         f"{sum(flags)}/{len(flags)}", str(dims) if dims else "-"])
    out += _table(rows)
    recent = store.runs()[-runs:] if runs else []
    out += ["", f"recent runs ({len(recent)} of {len(store.runs())}):" if recent else
            "no runs yet (python -m executive.run writes one per operation)"]
    for r in recent:
        reason = r.reason if isinstance(r.reason, str) else ("" if r.reason is None else
                                                             str(r.reason))
        out.append(f"  {_when(r.started)}  {r.device:<18} {r.skill:<18} {r.outcome:<12} "
                   f"tries {r.tries}  {reason[:60]}")
    return out


def _table(rows: list[list[str]]) -> list[str]:
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    return ["  ".join(c.ljust(w) for c, w in zip(row, widths)).rstrip() for row in rows]


def export(store, device: str, out: Path, skill: str | None = None) -> int:
    """Write the examples of ``device`` (or of one skill) to CSV (metadata) or NPZ (metadata
    and feature vectors, loadable with ``allow_pickle=False``); returns the count."""
    record = store.device(device)                  # StoreError naming the known devices
    skills = (skill,) if skill else tuple(record.skills)
    if skill and skill not in record.skills:
        raise ConfigError(f"device '{device}' has no skill '{skill}' (its skills: "
                          f"{', '.join(record.skills)})")
    examples = [(s, e) for s in skills for e in store.examples(device, s)]
    suffix = out.suffix.lower()
    if suffix not in (".csv", ".npz"):
        raise ConfigError(f"--out {out}: export writes .csv or .npz, not '{suffix or '(none)'}'")
    if out.exists():
        raise ConfigError(f"--out {out}: already exists; export never overwrites a file")
    out.parent.mkdir(parents=True, exist_ok=True)
    rows = [(e.id, s, int(e.label), e.status, e.origin, *map(float, e.point), e.frame_id,
             "" if e.pose_id is None else e.pose_id, e.stamp, e.tag) for s, e in examples]
    if suffix == ".csv":
        with out.open("w", newline="", encoding="utf-8") as handle:
            writer = csv.writer(handle)
            writer.writerow(_EXPORT_COLUMNS)
            writer.writerows(rows)
        return len(rows)
    width = max((e.features.size for _, e in examples), default=0)
    features = np.zeros((len(examples), width), np.float32)
    for i, (_, e) in enumerate(examples):
        features[i, :e.features.size] = e.features
    np.savez_compressed(
        out, features=features, label=np.array([r[2] for r in rows], np.int8),
        point=np.array([r[5:8] for r in rows], float).reshape(-1, 3),
        id=np.array([r[0] for r in rows], np.int64), skill=np.array([r[1] for r in rows], str),
        status=np.array([r[3] for r in rows], str), origin=np.array([r[4] for r in rows], str),
        frame_id=np.array([r[8] for r in rows], str),
        pose_id=np.array([-1 if r[9] == "" else r[9] for r in rows], np.int64),
        stamp=np.array([r[10] for r in rows], float), tag=np.array([r[11] for r in rows], str),
        device=np.array(device))
    return len(rows)


def forget(store, device: str) -> dict[str, int]:
    """Delete everything the store holds about ``device`` in one transaction; rows deleted per
    table."""
    store.device(device)                           # StoreError naming the known devices

    def delete(conn):
        return {table: conn.execute(f"DELETE FROM {table} WHERE "
                                    f"{'name' if table == 'devices' else 'device'} = ?",
                                    (device,)).rowcount
                for table in _TABLES if _has_table(conn, table)}
    return store._write(delete)


def _has_table(conn, table: str) -> bool:
    return conn.execute("SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?",
                        (table,)).fetchone() is not None


def _parser() -> _ArgumentParser:
    p = _ArgumentParser(prog="python -m executive.store", description=__doc__.split("\n\n")[0])
    add_logging_options(p)
    p.add_argument("--store", default=None,
                   help="device store file (default: $HOMESKILLS_STORE, else store.sqlite in "
                        "the per-user data directory)")
    verbs = p.add_subparsers(dest="verb", metavar="VERB")
    show = verbs.add_parser("show", help="devices, skills, examples, convergence, runs (default)")
    show.add_argument("--runs", type=int, default=10, help="recent runs to list (10)")
    ex = verbs.add_parser("export", help="a device's examples as CSV or NPZ")
    ex.add_argument("device")
    ex.add_argument("--out", required=True, metavar="FILE", help=".csv or .npz")
    ex.add_argument("--skill", default=None, help="only this skill's examples")
    back = verbs.add_parser("backup", help="copy the store into one file (SQLite online backup)")
    back.add_argument("target", help="the new file")
    back.add_argument("--overwrite", action="store_true", help="replace an existing file")
    fg = verbs.add_parser("forget", help="delete a device and all its examples and runs")
    fg.add_argument("device")
    fg.add_argument("--yes", action="store_true", help="really delete (else: say what would go)")
    fg.add_argument("--no-backup", action="store_true",
                    help="do not write a backup beside the store first")
    return p


@guard
def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    from executive.wiring import default_store_path
    from learning.store import DeviceStore
    path = Path(args.store) if args.store else default_store_path()
    if not path.exists():
        raise ConfigError(f"{path}: no store there yet (the home tour creates it; --store or "
                          f"$HOMESKILLS_STORE choose another)")
    verb = args.verb or "show"
    with DeviceStore.open(path, read_only=verb in ("show", "export", "backup")) as store:
        if verb == "show":
            print("\n".join(summary(store, runs=getattr(args, "runs", 10))))
        elif verb == "export":
            n = export(store, args.device, Path(args.out), args.skill)
            print(f"wrote {n} examples of {args.device} to {args.out}")
        elif verb == "backup":
            if Path(args.target).exists() and not args.overwrite:
                raise ConfigError(f"{args.target}: already exists; a backup never overwrites a "
                                  f"file (--overwrite replaces it)")
            target = store.backup(args.target, overwrite=args.overwrite)
            print(f"backed up {path} to {target} ({disk_size(Path(target)) / 1e6:.2f} MB)")
        else:
            return _forget(store, path, args)
    return 0


def _forget(store, path: Path, args) -> int:
    record = store.device(args.device)
    counts = {s: store.label_balance(args.device, s) for s in record.skills}
    what = ", ".join(f"{s}: {sum(b.values())} examples" for s, b in counts.items())
    if not args.yes:
        print(f"would forget device '{args.device}' ({what}, its runs and convergence); "
              f"run again with --yes")
        return 1
    if not args.no_backup:
        backup = path.with_name(f"{path.stem}.before-forget-{args.device}-"
                                f"{time.strftime('%Y%m%d-%H%M%S')}{path.suffix}")
        store.backup(backup)
        log.info("backup of the store before forgetting: %s", backup)
    deleted = forget(store, args.device)
    print(f"forgot device '{args.device}': " +
          ", ".join(f"{n} {table}" for table, n in deleted.items() if n))
    return 0


if __name__ == "__main__":
    sys.exit(main())
