"""`renderer plugins`: every Mitsuba 3 plugin type by kind, whether we support it, and the
parameters we read (from the registry and each plugin's documented `Parameters:`)."""
from __future__ import annotations

from . import registry
from .scene.catalogue import MITSUBA_PLUGINS


def plugin_table(kinds=None) -> list[str]:
    """The lines `renderer plugins` prints, for `kinds` (default: all)."""
    from .integrators import MITSUBA_TYPES

    lines = []
    for kind in kinds or registry.KINDS:
        ours = registry.registered(kind)
        names = list(MITSUBA_PLUGINS.get(kind, ())) + sorted(set(ours) - set(MITSUBA_PLUGINS.get(kind, ())))
        if kind == "integrator":
            runnable = set(MITSUBA_TYPES)
            lines.append(f"{kind} ({len(runnable)} of {len(names)} run; every type loads and "
                         "can be rendered with --integrator)")
            for name in names:
                mark = "yes" if name in runnable else "no"
                detail = f"runs as our '{MITSUBA_TYPES[name]}'" if name in runnable else ""
                lines.append(f"  {name:18s} {mark:4s} {detail}".rstrip())
            continue
        lines.append(f"{kind} ({sum(n in ours for n in names)} of {len(names)} supported)")
        for name in names:
            cls = ours.get(name)
            if cls is None:
                lines.append(f"  {name:18s} no")
                continue
            lines.append(f"  {name:18s} yes  {cls.__module__}.{cls.__name__}")
            for pname, ptype, text in registry.parameters(cls):
                lines.append(f"      {pname} ({ptype}): {text}" if ptype else f"      {pname}: {text}")
    return lines


def cmd_plugins(args) -> int:
    kinds = [args.kind] if args.kind else None
    if args.kind and args.kind not in registry.KINDS:
        raise ValueError(f"unknown plugin kind '{args.kind}'; kinds: {', '.join(registry.KINDS)}")
    for line in plugin_table(kinds):
        print(line)
    return 0


def add_subparsers(sub) -> None:
    p = sub.add_parser("plugins", help="list Mitsuba's plugin types, which we support and the "
                                       "parameters we read")
    p.add_argument("kind", nargs="?", help=f"one kind: {', '.join(registry.KINDS)}")
    p.set_defaults(func=cmd_plugins)
