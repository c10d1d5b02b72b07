"""python -m modalkin.view: serves the viewer until interrupted (Ctrl-C)."""

import argparse
import os
import sys
import time

import modalkin as mk

from .viewer import ARMS, DEFAULT_ARM, Viewer


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m modalkin.view", description=__doc__)
    parser.add_argument("--host", default="127.0.0.1", help="address to serve on (0.0.0.0: every interface)")
    parser.add_argument("--port", type=int, default=8080, help="port (0: any free one)")
    parser.add_argument("--model", default="msf11", choices=mk.model_names(), help="section model")
    parser.add_argument("--arm", default=DEFAULT_ARM, metavar="ARM",
                        help="the arm to start with: an arm file (.json, docs/arm_file.md) or one of: " +
                             "; ".join(ARMS))
    args = parser.parse_args(argv)
    is_file = args.arm.endswith(".json") or os.path.sep in args.arm
    if not is_file and args.arm not in ARMS:
        parser.error(f"--arm {args.arm!r}: not an arm file (.json) nor one of: " + "; ".join(ARMS))
    if is_file:
        try:
            mk.Arm.load(args.arm)  # its errors before a server starts
        except (OSError, mk.ArmFileError) as e:
            parser.error(f"--arm: {e}")
    viewer = Viewer(host=args.host, port=args.port, model=args.model)
    if is_file:
        viewer.open_arm_file(args.arm)
    elif args.arm != DEFAULT_ARM:
        viewer.select_arm(args.arm)
    print(f"modalkin viewer on {viewer.url} (Ctrl-C stops it; on a machine without a GPU, "
          f"{viewer.url}/?fixedDpr=1 spares the software renderer viser's resolution changes)", flush=True)
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        pass
    finally:
        viewer.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
