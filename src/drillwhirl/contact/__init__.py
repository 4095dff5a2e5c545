"""The wall: its parameters (:class:`ContactLaw`) and the compiled, pure contact laws
(normal force that can only push, friction that opposes slip, the switching function)."""
from .wall import ContactLaw

__all__ = ["ContactLaw"]
