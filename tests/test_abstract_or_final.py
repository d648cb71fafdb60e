"""equinox's abstract-or-final rule over every `eqx.Module` of debrisjax: a concrete class is
never subclassed, and a concrete method is never overridden (a hook meant to be overridden is
an abstract method or an `eqx.AbstractVar` field of an abstract base)."""

import abc
import importlib
import inspect
import pkgutil

import equinox as eqx

import debrisjax


def _debrisjax_modules() -> list[type]:
    for info in pkgutil.walk_packages(debrisjax.__path__, "debrisjax."):
        if not info.name.endswith("__main__"):  # running it would start the command line
            importlib.import_module(info.name)
    found, pending = [], [eqx.Module]
    while pending:
        for sub in pending.pop().__subclasses__():
            pending.append(sub)
            if sub.__module__.startswith("debrisjax") and sub not in found:
                found.append(sub)
    return found


def _is_abstract(cls: type) -> bool:
    return bool(
        getattr(cls, "__abstractmethods__", ())
        or getattr(cls, "__abstractvars__", {})
        or getattr(cls, "__abstractclassvars__", {})
    )


def _is_abstract_member(member) -> bool:
    if isinstance(member, property):
        member = member.fget
    return getattr(member, "__isabstractmethod__", False)


def violations(classes) -> list[str]:
    """Each concrete base of a class, and each concrete method of a base of the same package
    that a class redefines. Bases from other packages (diffrax's solvers) keep their own
    contract: their concrete hooks (e.g. `AbstractSolver.order`) are meant to be overridden."""
    found = []
    for cls in classes:
        package = cls.__module__.split(".")[0]
        for base in cls.__mro__[1:]:
            if base in (eqx.Module, object) or not issubclass(base, eqx.Module):
                continue
            if not _is_abstract(base):
                found.append(f"{cls.__qualname__} subclasses the concrete {base.__qualname__}")
        for name in cls.__dict__:
            if (name.startswith("__") and name.endswith("__")) or name.startswith("_abc"):
                continue
            for base in cls.__mro__[1:]:
                if name in base.__dict__:
                    if base.__module__.split(".")[0] == package and not _is_abstract_member(
                        base.__dict__[name]
                    ):
                        found.append(
                            f"{cls.__qualname__}.{name} overrides the concrete "
                            f"{base.__qualname__}.{name}"
                        )
                    break
    return found


def test_every_debrisjax_module_is_abstract_or_final():
    classes = _debrisjax_modules()
    assert len(classes) > 30  # the walk found the package's Modules
    assert violations(classes) == []


def test_the_checker_catches_a_concrete_base_and_an_overridden_method():
    class AbstractHook(eqx.Module):
        @abc.abstractmethod
        def required(self): ...

        def concrete(self):
            return 0

    class Final(AbstractHook):
        def required(self):
            return 1

    class OverridesConcrete(AbstractHook):
        def required(self):
            return 1

        def concrete(self):
            return 2

    class SubclassOfFinal(Final):
        pass

    for cls in (AbstractHook, Final, OverridesConcrete, SubclassOfFinal):
        cls.__module__ = "debrisjax.selftest"
    assert inspect.isabstract(AbstractHook)
    assert violations([AbstractHook, Final]) == []
    assert violations([OverridesConcrete]) == [
        f"{OverridesConcrete.__qualname__}.concrete overrides the concrete "
        f"{AbstractHook.__qualname__}.concrete"
    ]
    assert violations([SubclassOfFinal]) == [
        f"{SubclassOfFinal.__qualname__} subclasses the concrete {Final.__qualname__}"
    ]
