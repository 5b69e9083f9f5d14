#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The adom Python package as a user installs it: a fresh venv seeing the system's packages
# (Debian's grpcio and protobuf), `pip install` of the build's package with no network, and the
# example run from outside the checkout (so only the installed package can serve it) clearing a
# pile on a fresh adom-server.
#   python_package_test.sh ADOM_SERVER BUILD_PYTHON_DIR EXAMPLES_DIR
set -euo pipefail
server=$1 package=$2 examples=$3
work=$(mktemp -d)
"$server" --listen 127.0.0.1:0 --log-level warn --engine mujoco >"$work/server.txt" &
pid=$!
trap 'kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; rm -rf "$work"' EXIT
/usr/bin/python3 -m venv --system-site-packages "$work/venv"
cp -r "$package" "$work/package"  # pip builds in place: not in the build tree
"$work/venv/bin/pip" install --quiet --no-index --no-build-isolation "$work/package"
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
PY
# --help is whole: the docstring's last sentence is in it.
grep -q 'needs --system-site-packages to see them' <<<"$("$work/venv/bin/python" clear_pile.py --help)" ||
  { echo "--help is cut off"; exit 1; }
# A Python without grpc is told which interpreter it ran under.
/usr/bin/python3 -m venv --without-pip "$work/bare"
if "$work/bare/bin/python" clear_pile.py 2>"$work/err.txt"; then echo "ran without grpc"; exit 1; fi
grep -q "the Python at $work/bare/bin/python has no grpc module" "$work/err.txt" || { cat "$work/err.txt"; exit 1; }
echo "python package: installed into a venv, cleared a pile"
