"""CSV tables written by rank 0: probes.csv, diagnostics.csv and balance.csv (the header
names units).

Every row is flushed to the operating system when it is written, so a killed run loses no
row it wrote. A run continued from a checkpoint first drops the rows written after the
checkpoint (by the run that was killed after it): the continued run writes them again,
so the table never has a duplicate row and its key column never runs backwards.
"""

import csv
import os


def _rewrite(path, header, rows):
    """Replace `path` by header + rows atomically (temporary name, fsync, rename)."""
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(header)
        writer.writerows(rows)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def truncate_after(path, key, until):
    """Drop the rows of CSV `path` whose column `key` (a column index) exceeds `until`,
    and every row after the first such row; returns the number of rows dropped.

    Values in the file carry 10 significant digits (Table.row), so a row belongs to the
    kept part when its key is at most `until` plus a relative 1e-9."""
    if not path.exists():
        return 0
    text = path.read_text()
    cut = not text.endswith("\n")  # the last row was being written when the run died
    lines = list(csv.reader(text.splitlines()))
    if not lines:
        return 0
    header, rows = lines[0], lines[1:]
    complete = rows[:-1] if cut and rows else rows
    limit = until + 1e-9 * max(1.0, abs(until))
    keep = 0
    for row in complete:
        try:
            value = float(row[key])
        except (IndexError, ValueError):
            break
        if value > limit or len(row) != len(header):
            break
        keep += 1
    if keep < len(rows):
        _rewrite(path, header, rows[:keep])
    return len(rows) - keep


def widen_faces(path, count):
    """Give balance.csv `count` face columns (a restart on more ranks than the run that
    wrote it): the existing rows get empty cells in the new columns."""
    with open(path, newline="") as f:
        lines = list(csv.reader(f))
    if not lines:
        return
    header, rows = lines[0], lines[1:]
    have = sum(1 for c in header if c.startswith("face"))
    if have >= count:
        return
    header = header + [f"face{k} [m]" for k in range(have, count)]
    _rewrite(path, header, [row + [""] * (len(header) - len(row)) for row in rows])


class Table:
    """Append-only CSV file, on rank 0 only (other ranks pass is_root=False).

    append: continue an existing file (a restart) instead of starting a new one; with
    until = (column index, value) the rows after that value are dropped first."""

    def __init__(self, path, columns, is_root, append=False, until=None):
        self.is_root = is_root
        self.path = path
        self.dropped = 0
        if is_root:
            if append and until is not None:
                self.dropped = truncate_after(path, *until)
            mode = "a" if append and path.exists() else "w"
            self.file = open(path, mode, newline="")
            self.writer = csv.writer(self.file)
            if mode == "w":
                self.writer.writerow(columns)
                self.file.flush()

    def row(self, values):
        if self.is_root:
            self.writer.writerow([f"{v:.10g}" if isinstance(v, float) else v for v in values])
            self.file.flush()

    def close(self):
        if self.is_root:
            self.file.close()
