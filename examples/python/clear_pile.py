#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Clear a pile over adom's gRPC API with the adom package's client.

Creates a session on a generated pile, then observes, selects and removes until no box is left
(or the selector finds no safe option), then closes the session. Prints one line per removal;
exits 1 with the gRPC status on a failed call, 2 on bad arguments.

    pip install build/python          # the adom package (adom.client and the adom.v1 stubs)
    python3 examples/python/clear_pile.py --server 127.0.0.1:50051

From a checkout the build tree's package (build/python) is used when none is installed. Debian's
python3-grpcio and python3-protobuf serve /usr/bin/python3 (scripts/setup installs them); a venv
needs --system-site-packages to see them.
"""

import argparse
import os
import sys

try:
    import grpc  # noqa: F401  (the adom package needs it; say so before importing it)
except ImportError:
    sys.exit(f"clear_pile.py: the Python at {sys.executable} has no grpc module: run it with "
             "/usr/bin/python3 (Debian's python3-grpcio, installed by scripts/setup) or from a "
             "venv made with --system-site-packages")

try:
    from adom.client import CallFailed, Client, KNOWLEDGE
except ImportError:
    # Run from a checkout: fall back to the build tree's package.
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "build", "python"))
    try:
        from adom.client import CallFailed, Client, KNOWLEDGE
    except ImportError:
        sys.exit(f"clear_pile.py: the Python at {sys.executable} has no adom package: "
                 "`pip install build/python` after building (bash scripts/build), or set "
                 "PYTHONPATH to the build's python folder")


def parse_args():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--server", default="127.0.0.1:50051", help="HOST:PORT of adom-server")
    p.add_argument("--token-file", help="send this file's token as 'authorization: Bearer ...'")
    p.add_argument("--seed", type=int, default=7, help="seed of the generated pile")
    p.add_argument("--objects", type=int, default=8, help="boxes in the pile (0: 5..25)")
    p.add_argument("--engine", default="", help="physics engine (the server's when empty)")
    p.add_argument("--selector", default="kba", help="a selector the server lists")
    p.add_argument("--knowledge", choices=sorted(KNOWLEDGE), default="full")
    p.add_argument("--timeout", type=float, default=120.0, help="seconds per call")
    args = p.parse_args()
    if args.seed < 0:
        p.error("--seed must be >= 0")
    return args


def clear(session, args):
    total, step = 0.0, 0
    while True:
        if not session.observe(args.knowledge).objects:
            print(f"cleared in {step} removals, total sum dU {total:.4g} J")
            return
        result = session.select(args.selector, args.knowledge)
        if not result.HasField("selected"):
            print(f"{args.selector} found no safe option among {len(result.observed)} boxes; stopping")
            return
        step += 1
        # KBA suggests the direction to lift along; straight up otherwise.
        answer = session.remove(result.selected, approach=result.direction)
        total += answer.result.sum_du
        print(f"step {step}: removed box {result.selected}: max dU {answer.result.max_du:.4g} J, "
              f"sum dU {answer.result.sum_du:.4g} J, {len(answer.scene.objects)} left", flush=True)


def main():
    args = parse_args()
    token = None
    if args.token_file:
        with open(args.token_file, encoding="utf-8") as f:
            token = f.read().strip()
    try:
        client = Client(args.server, token=token, timeout=args.timeout)
    except ValueError as e:  # the token cannot be sent; the sentence does not show it
        sys.exit(f"clear_pile.py: --token-file {args.token_file}: {e}")
    with client:
        try:
            with client.create_session(args.seed, args.objects, args.engine) as session:
                print(f"session {session.id}: clearing with {args.selector} ({args.knowledge} knowledge)")
                clear(session, args)
        except CallFailed as e:
            sys.exit(f"clear_pile.py: {e}")


if __name__ == "__main__":
    main()
