"""LLM / VLM providers for constraint generation and perception (extra ``ipack[llm]``).

Generators are chosen by spec: ``llm:openai/gpt-5``, ``llm:anthropic/claude-sonnet-4-5``,
``llm:gemini/gemini-3-flash``, ``llm:ollama/qwen3``,
``llm:openai-compatible/<model>?base_url=http://host:port/v1`` (see ``spec``).
"""

from ipack.semantics.llm.answers import (
    AnswerInvalid,
    ConstraintAnswer,
    SeenItem,
    SelectionAnswer,
    parse_constraints,
    parse_selection,
)
from ipack.semantics.llm.cache import AnswerCache
from ipack.semantics.llm.generator import LLMGenerator, prompt
from ipack.semantics.llm.providers import AnthropicChat, ChatResult, Message, OpenAIChat
from ipack.semantics.llm.spec import LLMSpec, parse_spec
from ipack.semantics.llm.vision import select_items

__all__ = [
    "AnswerCache",
    "AnswerInvalid",
    "AnthropicChat",
    "ChatResult",
    "ConstraintAnswer",
    "LLMGenerator",
    "LLMSpec",
    "Message",
    "OpenAIChat",
    "SeenItem",
    "SelectionAnswer",
    "parse_constraints",
    "parse_selection",
    "parse_spec",
    "prompt",
    "select_items",
]
