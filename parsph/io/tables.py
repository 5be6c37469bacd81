"""CSV tables written by rank 0: probes.csv and diagnostics.csv (header names units)."""

import csv


class Table:
    """Append-only CSV file; on rank 0 only (other ranks pass is_root=False)."""

    def __init__(self, path, columns, is_root, append=False):
        self.is_root = is_root
        self.path = path
        if is_root:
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
