"""/v1/work-orders: the MES posts an order; idempotent on its own order id."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Depends, Response

from app.access import Principal
from app.api.auth import MES, require
from app.api.deps import ContainerDep
from app.api.problems import Problem
from app.api.schemas import WorkOrderCreate, WorkOrderPublic
from app.catalog import SpecificationNotFound
from app.domain.episode.events import WorkOrderAccepted
from app.service import episode_id_for

router = APIRouter(prefix="/v1/work-orders", tags=["work orders"])


@router.post("", status_code=201, response_model=WorkOrderPublic)
def create_work_order(body: WorkOrderCreate, response: Response, container: ContainerDep,
                      caller: Annotated[Principal, Depends(require(*MES))]) -> WorkOrderPublic:
    """Accept a work order and start its episode; a repeat of the same order returns it again."""
    try:
        spec = container.catalog.get(body.specification).spec
    except SpecificationNotFound:
        raise Problem(422, "validation-error", "Request is not valid",
                      f"specification: no specification with revision {body.specification}",
                      [{"field": "specification", "message": "unknown revision"}]) from None
    episode_id = episode_id_for(body.order_id)
    order = WorkOrderAccepted(
        episode_id=episode_id, order_id=body.order_id, specification=body.specification,
        specification_id=spec.id, instruction=body.instruction, part_serial=body.part_serial,
        cell=body.cell, budgets=body.budgets, method=body.method,
        accepted_by=caller.key_id)
    _, created = container.service.accept(order)
    if not created:
        response.status_code = 200
    url = f"/v1/episodes/{episode_id}"
    response.headers["Location"] = url
    return WorkOrderPublic(episode_id=episode_id, order_id=body.order_id, created=created,
                           episode_url=url)
