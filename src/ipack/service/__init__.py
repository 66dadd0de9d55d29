"""REST planning service (extra ``ipack[service]``): ``ipack serve``."""

from ipack.service.app import ServiceConfig, create_app
from ipack.service.config import load_service_config
from ipack.service.generators import GeneratorNotAllowed, GeneratorPolicy, parse_generator_entries

__all__ = [
    "GeneratorNotAllowed",
    "GeneratorPolicy",
    "ServiceConfig",
    "create_app",
    "load_service_config",
    "parse_generator_entries",
]
