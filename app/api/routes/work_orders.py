"""/v1/work-orders: the MES posts an order, idempotent on its own order id, and looks it up by
that id; /v1/episodes/{id}/callbacks shows every delivery attempt of the order's callback."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Depends, Response

from app.access import Principal
from app.api.auth import MES, READ_EPISODES, require
from app.api.deps import ContainerDep
from app.api.problems import Problem
from app.api.schemas import (
    AttemptResult,
    CallbackAttemptPublic,
    CallbacksPublic,
    CallbackState,
    WorkOrderCreate,
    WorkOrderDetailPublic,
    WorkOrderPublic,
)
from app.catalog import SpecificationNotFound
from app.domain.episode.events import WorkOrderAccepted
from app.mes import (
    CallbackAbandoned,
    CallbackAttemptFailed,
    CallbackDelivered,
    allowed_hosts,
    delivery_id_for,
    host_allowed,
    read_history,
)
from app.service import Episode, EpisodeNotFound, episode_id_for

router = APIRouter(tags=["work orders"])
Reader = [Depends(require(*READ_EPISODES))]


def _invalid(field: str, message: str) -> Problem:
    return Problem(422, "validation-error", "Request is not valid", f"{field}: {message}",
                   [{"field": field, "message": message}])


@router.post("/v1/work-orders", status_code=201, response_model=WorkOrderPublic)
def create_work_order(body: WorkOrderCreate, response: Response, container: ContainerDep,
                      caller: Annotated[Principal, Depends(require(*MES))]) -> WorkOrderPublic:
    """Accept a work order and start its episode; a repeat of the same order returns it again."""
    try:
        spec = container.catalog.get(body.specification).spec
    except SpecificationNotFound:
        raise _invalid("specification",
                       f"no specification with revision {body.specification}") from None
    callback = None
    if body.callback_url is not None:
        callback = str(body.callback_url)
        allowed = allowed_hosts(container.settings.callback_allowed_hosts)
        if not host_allowed(callback, allowed):
            raise _invalid("callback_url", f"host '{body.callback_url.host}' is not an allowed "
                           f"callback host (allowed: {', '.join(allowed)})")
    episode_id = episode_id_for(body.order_id)
    if container.settings.grounder == "embedded" and not _exists(container, episode_id):
        _refuse_ungroundable(container, body.specification, body.instruction)
    order = WorkOrderAccepted(
        episode_id=episode_id, order_id=body.order_id, specification=body.specification,
        specification_id=spec.id, instruction=body.instruction, part_serial=body.part_serial,
        cell=body.cell, budgets=body.budgets, method=body.method,
        accepted_by=caller.key_id, callback_url=callback)
    _, created = container.service.accept(order)
    if not created:
        response.status_code = 200
    url = f"/v1/episodes/{episode_id}"
    response.headers["Location"] = url
    return WorkOrderPublic(episode_id=episode_id, order_id=body.order_id, created=created,
                           episode_url=url)


def _exists(container: ContainerDep, episode_id: str) -> bool:
    try:
        container.service.read(episode_id)
    except EpisodeNotFound:
        return False
    return True


def _refuse_ungroundable(container: ContainerDep, specification: str, instruction: str) -> None:
    """An instruction the embedded grounder cannot account for is refused before anything is
    stored: a 422 naming the words, with what the specification can inspect."""
    grounder = container.catalog.grounder(specification)
    g = grounder.ground(instruction)
    if g.abstained is None:
        return
    words = list(g.unexplained)
    message = (f"the instruction cannot be grounded in {specification}: {g.abstained}")
    raise Problem(422, "instruction-not-groundable", "The instruction names nothing the "
                  "specification inspects", message,
                  [{"field": "instruction", "message": g.abstained, "words": words}],
                  extensions={"unexplained": words, "inspectable": grounder.inspectable(),
                              "grounder": g.grounder, "lexicon": g.lexicon})


@router.get("/v1/work-orders/{mes_order_id:path}", response_model=WorkOrderDetailPublic,
            dependencies=Reader)
def get_work_order(mes_order_id: str, container: ContainerDep) -> WorkOrderDetailPublic:
    """A work order by the MES's own order id: its episode's state and its callback attempts."""
    try:
        ep = container.service.read(episode_id_for(mes_order_id))
    except EpisodeNotFound:
        ep = None
    order = ep.state.order if ep is not None else None
    if ep is None or order is None or order.order_id != mes_order_id:
        raise Problem(404, "work-order-not-found", "No such work order",
                      f"no work order with order id {mes_order_id!r}")
    callbacks = _callbacks(ep, container)
    url = f"/v1/episodes/{ep.episode_id}"
    return WorkOrderDetailPublic(
        order_id=order.order_id, episode_id=ep.episode_id, episode_url=url,
        report_url=f"{url}/report", specification=order.specification,
        specification_id=order.specification_id, part_serial=order.part_serial,
        cell=order.cell, method=order.method, accepted_at=ep.recorded[0].recorded_at.isoformat(),
        phase=ep.state.phase, closed=ep.state.closed, outcome=ep.state.outcome,
        sorted_to=ep.state.sorted_to, callback_url=order.callback_url,
        callback_state=callbacks.state, callbacks=callbacks.attempts)


@router.get("/v1/episodes/{episode_id}/callbacks", response_model=CallbacksPublic,
            dependencies=Reader)
def get_callbacks(episode_id: str, container: ContainerDep) -> CallbacksPublic:
    """The episode's MES callback: target, state and every recorded delivery attempt."""
    return _callbacks(container.service.read(episode_id), container)


def _callbacks(ep: Episode, container: ContainerDep) -> CallbacksPublic:
    order = ep.state.order
    url = order.callback_url if order is not None else None
    history = read_history(container.ledger, ep.episode_id)
    attempts = []
    for rec in history.attempts:
        e = rec.event
        result: AttemptResult = (
            "delivered" if isinstance(e, CallbackDelivered)
            else "abandoned" if isinstance(e, CallbackAbandoned) else "failed")
        attempts.append(CallbackAttemptPublic(
            attempt=e.attempt, result=result, recorded_at=rec.recorded_at.isoformat(),
            attempted_at=getattr(e, "attempted_at", None),
            status_code=getattr(e, "status_code", None), error=getattr(e, "error", None),
            next_attempt_in_s=(e.next_attempt_in_s if isinstance(e, CallbackAttemptFailed)
                               else None),
            reason=e.reason if isinstance(e, CallbackAbandoned) else None,
            position=rec.position))
    state: CallbackState
    if url is None:
        state = "none"
    elif not ep.state.closed:
        state = "awaiting-close"
    else:
        state = history.state
    return CallbacksPublic(
        episode_id=ep.episode_id, order_id=order.order_id if order is not None else None,
        url=url, delivery_id=delivery_id_for(ep.episode_id) if url else None, state=state,
        attempts=attempts)
