"""MathML 2 content markup (the `calculation` of a DAVE-ML variable) to the nested-tuple
expressions of `debrisjax.sixdof.DaveMLFunction`."""

import math

from .._config_error import ConfigError

UNARY = {"abs", "sqrt", "sin", "cos", "tan", "arcsin", "arccos", "arctan", "exp", "ln",
         "floor", "ceiling", "not"}  # fmt: skip
BINARY = {"divide", "power", "lt", "leq", "gt", "geq", "eq", "neq"}
MANY = {"plus", "times", "min", "max", "and", "or"}
"""The operators read, by number of arguments (minus takes one or two; root one, with an
optional degree)."""
_CONSTANTS = {"pi": math.pi, "exponentiale": math.e}


def local(tag: str) -> str:
    """An XML tag without its namespace ("{http://...}apply" -> "apply")."""
    return tag.rsplit("}", 1)[-1]


def _number(element, where: str) -> tuple:
    text = (element.text or "").strip()
    if element.get("type") == "e-notation":
        separator = next(iter(element), None)
        text = f"{text}e{(separator.tail or '').strip() if separator is not None else ''}"
    try:
        return ("cn", float(text))
    except ValueError:
        raise ConfigError(f"{where}: <cn> {text!r} is not a number") from None


def _piecewise(element, where: str) -> tuple:
    pieces, otherwise = [], None
    for child in element:
        parts = [expression(part, where) for part in child]
        if local(child.tag) == "piece" and len(parts) == 2:
            pieces.append((parts[0], parts[1]))
        elif local(child.tag) == "otherwise" and len(parts) == 1:
            otherwise = parts[0]
        else:
            raise ConfigError(f"{where}: malformed <{local(child.tag)}> in <piecewise>")
    return ("piecewise", tuple(pieces), otherwise)


def _arity_ok(op: str, count: int) -> bool:
    if op in UNARY:
        return count == 1
    if op in BINARY:
        return count == 2
    if op == "minus":
        return count in (1, 2)
    return op in MANY and count >= 1


def _apply(element, where: str) -> tuple:
    children = list(element)
    if not children:
        raise ConfigError(f"{where}: empty <apply>")
    op = local(children[0].tag)
    degree = [child for child in children[1:] if local(child.tag) == "degree"]
    args = tuple(expression(child, where) for child in children[1:] if child not in degree)
    if op == "root":
        if not degree:
            op = "sqrt"
        else:
            return ("power", *args, ("divide", ("cn", 1.0), expression(degree[0][0], where)))
    if not _arity_ok(op, len(args)):
        known = sorted(UNARY | BINARY | MANY | {"minus", "root"})
        if op in known:
            raise ConfigError(f"{where}: <{op}> cannot take {len(args)} arguments")
        raise ConfigError(f"{where}: unknown MathML operator <{op}> (known: {', '.join(known)})")
    return (op, *args)


def expression(element, where: str) -> tuple:
    """The expression of one MathML element (<apply>, <ci>, <cn>, <piecewise>, <pi/>,
    <exponentiale/>); `where` ("file: variable 'X'") starts every error message."""
    tag = local(element.tag)
    if tag == "apply":
        return _apply(element, where)
    if tag == "ci":
        return ("ci", (element.text or "").strip())
    if tag == "cn":
        return _number(element, where)
    if tag == "piecewise":
        return _piecewise(element, where)
    if tag in _CONSTANTS:
        return ("cn", _CONSTANTS[tag])
    raise ConfigError(f"{where}: unknown MathML element <{tag}>")


def references(expr) -> set[str]:
    """The varIDs that an expression reads."""
    op, *args = expr
    if op == "ci":
        return {args[0]}
    if op == "cn":
        return set()
    if op == "piecewise":
        parts = [part for piece in args[0] for part in piece]
        parts += [] if args[1] is None else [args[1]]
        return set().union(*map(references, parts))
    if op == "table":
        args = args[1:]
    return set().union(*map(references, args))
