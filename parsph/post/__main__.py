"""python -m parsph.post balance DIR   (slab faces and load over time -> DIR/balance.png)"""

import argparse
import sys

from . import balance


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m parsph.post", description=__doc__)
    ap.add_argument("what", choices=("balance",))
    ap.add_argument("dir")
    ap.add_argument("--png", help="output file (default DIR/WHAT.png)")
    args = ap.parse_args(argv)
    png = balance.figure(args.dir, args.png)
    sys.stdout.write(f"wrote {png}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
