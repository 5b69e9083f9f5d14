#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The adom Python package as a user installs it: the build's wheel into a fresh venv seeing the
# system's packages (Debian's grpcio and protobuf) with no network, and the example run from
# outside the checkout (so only the installed package can serve it) clearing a pile on a fresh
# adom-server; then into a venv that is not the system's (no system packages, no setuptools: a
# wheel needs neither), whose grpcio and protobuf come from elsewhere. Neither install writes
# into the build tree.
#   python_package_test.sh ADOM_SERVER BUILD_PYTHON_DIR EXAMPLES_DIR DIST_DIR
set -euo pipefail
server=$1 package=$2 examples=$3 dist=$4
wheel=$(ls "$dist"/adom-*-py3-none-any.whl)
work=$(mktemp -d)
"$server" --listen 127.0.0.1:0 --log-level warn --engine mujoco >"$work/server.txt" &
pid=$!
trap 'kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; rm -rf "$work"' EXIT
/usr/bin/python3 -m venv --system-site-packages "$work/venv"
before=$(find "$package" | sort)
"$work/venv/bin/pip" install --quiet --no-index "$wheel"
"$work/venv/bin/pip" show adom >"$work/show.txt"
grep -q '^Version: [0-9]' "$work/show.txt" || { echo "adom is not installed"; cat "$work/show.txt"; exit 1; }
cp "$examples/python/clear_pile.py" "$work/"
for _ in $(seq 200); do grep -q '^listening on' "$work/server.txt" && break; sleep 0.05; done
port=$(sed -n 's/^listening on .*:\([0-9][0-9]*\)$/\1/p' "$work/server.txt")
cd "$work"
"$work/venv/bin/python" -c 'import adom.client, sys; assert adom.client.__file__.startswith(sys.prefix), adom.client.__file__'
"$work/venv/bin/python" clear_pile.py --server "127.0.0.1:$port" --seed 1 --objects 6 | tee "$work/out.txt"
grep -q '^cleared in 6 removals' "$work/out.txt" || { echo "the pile was not cleared"; exit 1; }
# Mistakes are ValueErrors that say what is wrong; a token that cannot be sent is refused without
# being echoed (it is a secret).
"$work/venv/bin/python" - <<'PY'
from adom.client import Client, Session
try:
    Client("127.0.0.1:1", token="s3cret\nforged: yes")
    raise SystemExit("a token with a newline was accepted")
except ValueError as e:
    assert "s3cret" not in str(e) and "cannot be sent" in str(e), str(e)
try:
    Session(Client("127.0.0.1:1"), "s1").observe("Partial")
    raise SystemExit("an unknown knowledge mode was sent")
except ValueError as e:
    assert "full, partial, perceived, not 'Partial'" in str(e), str(e)
PY
# A whole task on the server: each step heard as it is made, the result returned; a bad planner
# is the server's INVALID_ARGUMENT.
"$work/venv/bin/python" - "127.0.0.1:$port" <<'PY'
import sys
from adom.client import CallFailed, Client
with Client(sys.argv[1]) as client:
    assert any(p.name == "oracle" and p.traits.uses_truth for p in client.planners())
    with client.create_session(seed=2, objects=6) as session:
        heard = []
        result = session.run_task("lookahead", on_step=heard.append)
        assert result.cleared and len(heard) == len(result.steps) == 6, (result, len(heard))
    with client.create_session(seed=2, objects=6) as session:
        try:
            session.run_task("nope")
            raise SystemExit("a bad planner was accepted")
        except CallFailed as e:
            assert e.code.name == "INVALID_ARGUMENT" and "no planner named 'nope'" in e.details
        # A second hand (docs/two-hands.md): holding the lifted box is refused with the
        # library's sentence; holding another box lifts both, and the result says which.
        try:
            session.remove(1, hold=1)
            raise SystemExit("holding the lifted box was accepted")
        except CallFailed as e:
            assert e.code.name == "INVALID_ARGUMENT" and "cannot hold box 1" in e.details, e
        lift, held = next((o.box.id, c.other) for o in session.observe().objects
                          for c in o.contacts if c.other > 0)
        answer = session.remove(lift, hold=held)
        assert answer.result.held == held and len(answer.scene.objects) == 4, answer
PY
# --help is whole: the docstring's last sentence is in it.
grep -q 'needs --system-site-packages to see them' <<<"$("$work/venv/bin/python" clear_pile.py --help)" ||
  { echo "--help is cut off"; exit 1; }
# A Python without grpc is told which interpreter it ran under.
/usr/bin/python3 -m venv --without-pip "$work/bare"
if "$work/bare/bin/python" clear_pile.py 2>"$work/err.txt"; then echo "ran without grpc"; exit 1; fi
grep -q "the Python at $work/bare/bin/python has no grpc module" "$work/err.txt" || { cat "$work/err.txt"; exit 1; }
# A venv that is not the system's: none of its packages, no setuptools. The wheel installs; pip
# says what it needs; with grpcio and protobuf put within its reach (here Debian's, as a user's
# `pip install grpcio protobuf` would), the client talks to the server.
/usr/bin/python3 -m venv "$work/own"
"$work/own/bin/pip" uninstall --quiet --yes setuptools 2>/dev/null || true
"$work/own/bin/python" -c 'import setuptools' 2>/dev/null && { echo "setuptools is still there"; exit 1; }
"$work/own/bin/pip" install --quiet --no-index --no-deps "$wheel"
shown=$("$work/own/bin/pip" show adom)
grep -q '^Requires: grpcio, protobuf' <<<"$shown" ||
  { echo "the wheel does not declare grpcio and protobuf: $shown"; exit 1; }
site=$("$work/own/bin/python" -c 'import sysconfig; print(sysconfig.get_path("purelib"))')
/usr/bin/python3 -c 'import google.protobuf, grpc, os; print(os.path.dirname(os.path.dirname(grpc.__file__)))' >"$site/debian-grpc.pth"
"$work/own/bin/python" - "127.0.0.1:$port" <<'PY'
import sys
import adom.client
from adom.client import Client
assert adom.client.__file__.startswith(sys.prefix), adom.client.__file__
with Client(sys.argv[1]) as client:
    assert any(p.name == "lookahead" for p in client.planners())
PY
[[ $(find "$package" | sort) == "$before" ]] || { echo "an install wrote into $package"; exit 1; }
echo "python package: the wheel installed into a venv and into one that is not the system's, cleared a pile"
