# SPDX-License-Identifier: Apache-2.0
"""A small client for adom-server: sessions whose calls carry the deadline and the token.

    from adom.client import Client
    with Client("127.0.0.1:50051") as client:
        with client.create_session(seed=7, objects=8) as session:
            result = session.select("kba")
            session.remove(result.selected, approach=result.direction)

Every call that fails raises CallFailed with the method, the status name and the server's
sentence. The messages are the generated stubs' (adom.v1), the schema of docs/api.md.
"""

import grpc

from adom.v1 import pile_service_pb2 as api
from adom.v1 import pile_service_pb2_grpc as api_grpc
from adom.v1 import results_pb2 as results
from adom.v1 import task_pb2 as tasks

KNOWLEDGE = {"full": results.KNOWLEDGE_MODE_FULL, "partial": results.KNOWLEDGE_MODE_PARTIAL,
             "perceived": results.KNOWLEDGE_MODE_PERCEIVED}


def knowledge_mode(name):
    """The Knowledge message of a mode's name, or ValueError naming the modes there are."""
    if name not in KNOWLEDGE:
        raise ValueError(f"knowledge is one of {', '.join(KNOWLEDGE)}, not {name!r:.40}")
    return api.Knowledge(mode=KNOWLEDGE[name])


def bearer_token_problem(token):
    """Why `token` cannot be sent in a header, or None; the answer never contains the token."""
    if not token:
        return "the token is empty"
    for i, c in enumerate(token):
        if not 0x21 <= ord(c) <= 0x7e:
            return (f"the token has a character that cannot be sent in a header (character {i + 1}"
                    f" of {len(token)} is a space, a control character or not ASCII); the token is"
                    " not shown")
    return None


class CallFailed(Exception):
    """A call the server refused: `method`, `code` (a grpc.StatusCode) and `details`."""

    def __init__(self, method, code, details):
        super().__init__(f"{method} failed: {code.name}: {details}")
        self.method, self.code, self.details = method, code, details


class Client:
    """A channel to adom-server; `timeout` is each call's deadline in seconds."""

    def __init__(self, server, token=None, timeout=120.0):
        if token is not None and bearer_token_problem(token):
            raise ValueError(bearer_token_problem(token))
        self.channel = grpc.insecure_channel(server)
        self.stub = api_grpc.PileServiceStub(self.channel)
        self.metadata = [("authorization", "Bearer " + token)] if token else []
        self.timeout = timeout

    def call(self, method, request):
        try:
            return getattr(self.stub, method)(request, timeout=self.timeout, metadata=self.metadata)
        except grpc.RpcError as e:
            raise CallFailed(method, e.code(), e.details()) from None

    def create_session(self, seed=1, objects=0, engine=""):
        """A session on a generated pile (objects 0: 5..25 boxes)."""
        request = api.CreateSessionRequest(
            generator=api.GeneratorSpec(seed=seed, objects=objects),
            physics=api.Physics(engine=engine))
        return Session(self, self.call("CreateSession", request).session_id)

    def selectors(self):
        return [s.name for s in self.call("ListSelectors", api.ListSelectorsRequest()).selectors]

    def planners(self):
        """The server's planners (PlannerDescription: name, traits.uses_truth, params...)."""
        return list(self.call("ListPlanners", api.ListPlannersRequest()).planners)

    def close(self):
        self.channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class Session:
    """One session of a Client; closed by close() or by leaving a `with` block."""

    def __init__(self, client, session_id):
        self.client, self.id = client, session_id

    def observe(self, knowledge="full"):
        return self.client.call("Observe", api.ObserveRequest(
            session_id=self.id, knowledge=knowledge_mode(knowledge)))

    def select(self, selector="kba", knowledge="full"):
        """The selector's SelectResult; `selected` is unset when it found no safe option."""
        return self.client.call("SelectObject", api.SelectObjectRequest(
            session_id=self.id, selector=selector,
            knowledge=knowledge_mode(knowledge))).result

    def remove(self, object_id, approach=None, hold=None, release=False):
        """The RemoveObjectResponse; `approach` (a Vec3, e.g. KBA's direction) or straight up.
        `hold`: a box a second hand holds where it is meanwhile, then lifts too (or, with
        `release`, lets go); docs/two-hands.md."""
        request = api.RemoveObjectRequest(session_id=self.id, object_id=object_id,
                                          release_held=release)
        if hold is not None:
            request.hold_object_id = hold
        if approach is not None and approach.ByteSize():
            request.approach.CopyFrom(approach)
        return self.client.call("RemoveObject", request)

    def run_task(self, planner="greedy:kba", task="clear", target=None, knowledge="full",
                 on_step=None, **options):
        """A whole task on the server (RunTask): `task` is "clear" or "retrieve" (with `target`,
        a box id). `on_step(step)` hears each TaskStep as it is made; the TaskResult is returned.
        `options` are RunTaskRequest fields (max_steps, views, stop_when_unsafe, step_seconds,
        params, selector_params, hands)."""
        if task not in ("clear", "retrieve"):
            raise ValueError(f"task is clear or retrieve, not {task!r:.40}")
        request = api.RunTaskRequest(
            session_id=self.id, planner=planner, knowledge=knowledge_mode(knowledge),
            task=tasks.TASK_KIND_RETRIEVE if task == "retrieve" else tasks.TASK_KIND_CLEAR,
            **options)
        if target is not None:
            request.target = target
        result = None
        try:
            for update in self.client.stub.RunTask(request, timeout=self.client.timeout,
                                                   metadata=self.client.metadata):
                if update.HasField("step") and on_step:
                    on_step(update.step)
                if update.HasField("result"):
                    result = update.result
        except grpc.RpcError as e:
            raise CallFailed("RunTask", e.code(), e.details()) from None
        if result is None:
            raise CallFailed("RunTask", grpc.StatusCode.INTERNAL, "the server sent no result")
        return result

    def close(self):
        self.client.call("CloseSession", api.CloseSessionRequest(session_id=self.id))

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        try:
            self.close()
        except CallFailed:
            if exc[0] is None:
                raise  # a failure inside the block is the one to report
