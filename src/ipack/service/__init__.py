"""REST planning service (extra ``ipack[service]``): ``ipack serve``."""

from ipack.service.app import ServiceConfig, create_app

__all__ = ["ServiceConfig", "create_app"]
