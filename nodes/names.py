# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""ROS 2 name resolution (rcl's rules), for the hosts that do not get it from rcl.

Why: under rclpy, rcl turns a port's topic into a fully qualified name; the local host has no rcl,
yet a bag recorded by ``ros2 bag record`` (``/tactile/predicted_field``) must replay into it and the
two hosts must wire the same graph. So this module does what ``rcl_expand_topic_name`` and
``rcl_remap_topic_name`` do, checked against rcl itself by the tests:

- a relative name goes under the node's namespace (``a`` in ``/robot`` is ``/robot/a``), ``~`` stands
  for the node's private namespace (``~/a`` is ``/robot/node/a``), ``{node}``/``{ns}``/``{namespace}``
  are substituted, an absolute name stays;
- remapping rules (``[node:]match:=replacement``, as ``--ros-args -r`` and launch's ``remappings``
  take them) are matched after both sides are expanded for the node; the first matching rule wins,
  a ``node:`` rule only for the node of that (final) name; ``__node:=``/``__name:=`` renames the
  node, ``__ns:=/ns`` moves it (namespace replacements must be absolute, as rcl requires);
- a name from a recording is resolved in the root namespace (our older recordings hold ``a/b``).

Pure functions; a bad name raises ValidationError saying what is wrong with it.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

from tactile_field_ros.validation import ValidationError
from tactile_field_ros_msg_adapters.recording.topic_names import root_qualified

__all__ = [
    "MAX_TOPIC_LENGTH",
    "ROOT_NAMESPACE",
    "NodeIdentity",
    "Remap",
    "expand_topic_name",
    "node_identity",
    "parse_remaps",
    "recorded_topic_name",
    "remaps_from_ros_args",
    "resolve_topic_name",
    "validate_namespace",
    "validate_node_name",
    "validate_topic_name",
]

ROOT_NAMESPACE = "/"
#: rmw's limit on a fully qualified topic name (255 minus the 8 bytes DDS prefixes take).
MAX_TOPIC_LENGTH = 255 - 8
#: Remapping rules that rename or move the node instead of a topic.
_NODE_NAME_KEYS = ("__node", "__name")
_NAMESPACE_KEY = "__ns"
#: rcl's URL-like prefix restricting a rule to topics (services are not ported here).
_TOPIC_SCHEME = "rostopic://"
_SUBSTITUTION = re.compile(r"\{([^{}]*)\}")
_NODE_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def validate_node_name(name: str) -> str:
    """A node name: letters, digits and '_', not starting with a digit (rmw_validate_node_name)."""
    if not isinstance(name, str) or not _NODE_NAME.fullmatch(name):
        raise ValidationError(f"node name {name!r}: must be non-empty letters, digits and '_', "
                              "not starting with a digit")
    return name


def validate_namespace(namespace: str) -> str:
    """A node namespace, made absolute as rcl does ('' is '/', 'robot' is '/robot')."""
    if not isinstance(namespace, str):
        raise ValidationError(f"namespace {namespace!r}: must be a string")
    ns = namespace if namespace.startswith("/") else "/" + namespace
    if ns == ROOT_NAMESPACE:
        return ns
    if ns.endswith("/"):
        raise ValidationError(f"namespace {namespace!r}: must not end with '/' unless it is '/'")
    _check_tokens(ns, f"namespace {namespace!r}")
    return ns


def _check_tokens(name: str, what: str) -> None:
    """Every '/'-separated token of a (substituted, absolute) name: [A-Za-z0-9_]+, no leading digit."""
    for token in name[1:].split("/"):
        if not token:
            raise ValidationError(f"{what}: must not contain repeated '/'")
        if not re.fullmatch(r"[A-Za-z0-9_]+", token):
            raise ValidationError(f"{what}: must contain only letters, digits, '_' and '/'")
        if token[0].isdigit():
            raise ValidationError(f"{what}: token {token!r} must not start with a digit")


def validate_topic_name(name: str) -> None:
    """A topic name before expansion (rcl_validate_topic_name): relative, absolute or '~' private."""
    if not isinstance(name, str) or not name:
        raise ValidationError(f"topic name {name!r}: must be a non-empty string")
    what = f"topic name {name!r}"
    if name.endswith("/"):
        raise ValidationError(f"{what}: must not end with '/'")
    if "~" in name[1:]:
        raise ValidationError(f"{what}: '~' is allowed only as the first character")
    if "//" in name:
        raise ValidationError(f"{what}: must not contain repeated '/'")
    if not re.fullmatch(r"[A-Za-z0-9_/~{}]+", name):
        raise ValidationError(f"{what}: must contain only letters, digits, '_', '/', '~' and '{{}}' substitutions")
    depth = 0
    for ch in name:
        depth += (ch == "{") - (ch == "}")
        if depth not in (0, 1):
            raise ValidationError(f"{what}: unbalanced or nested '{{}}'")
    if depth:
        raise ValidationError(f"{what}: unbalanced '{{}}'")
    for token in name.split("/"):
        if token[:1].isdigit():
            raise ValidationError(f"{what}: token {token!r} must not start with a digit")


def expand_topic_name(name: str, node: str, namespace: str = ROOT_NAMESPACE) -> str:
    """The fully qualified name of ``name`` for ``node`` in ``namespace`` (rcl_expand_topic_name)."""
    validate_topic_name(name)
    validate_node_name(node)
    ns = validate_namespace(namespace)
    prefix = "" if ns == ROOT_NAMESPACE else ns
    expanded = prefix + "/" + node + name[1:] if name.startswith("~") else name
    values = {"node": node, "ns": ns, "namespace": ns}

    def substitute(match: re.Match[str]) -> str:
        key = match.group(1)
        if key not in values:
            raise ValidationError(f"topic name {name!r}: unknown substitution {{{key}}}")
        return values[key]

    expanded = _SUBSTITUTION.sub(substitute, expanded)
    if not expanded.startswith("/"):
        expanded = prefix + "/" + expanded
    _check_full_name(expanded, f"topic name {name!r} (expanded to {expanded!r})")
    return expanded


def _check_full_name(name: str, what: str) -> None:
    """rmw_validate_full_topic_name: absolute, clean tokens, at most MAX_TOPIC_LENGTH characters."""
    if name.endswith("/"):
        raise ValidationError(f"{what}: must not end with '/'")
    _check_tokens(name, what)
    if len(name) > MAX_TOPIC_LENGTH:
        raise ValidationError(f"{what}: {len(name)} characters, more than rmw's {MAX_TOPIC_LENGTH}")


@dataclass(frozen=True)
class Remap:
    """One remapping rule ``[node:]match:=replacement``; ``node`` None applies to every node."""

    match: str
    replacement: str
    node: str | None = None

    @classmethod
    def parse(cls, rule: str) -> Remap:
        """Parse a rule as ``--ros-args -r`` takes it (``a:=b``, ``planner:a:=b``, ``__ns:=/robot``)."""
        if not isinstance(rule, str) or ":=" not in rule:
            raise ValidationError(f"remap rule {rule!r}: expected 'from:=to' or 'node:from:=to'")
        lhs, replacement = rule.split(":=", 1)
        node = None
        scheme_free = lhs.replace(_TOPIC_SCHEME, "", 1) if _TOPIC_SCHEME in lhs else lhs
        if ":" in scheme_free:
            node, _, lhs = lhs.partition(":")
            validate_node_name(node)
        match = lhs[len(_TOPIC_SCHEME):] if lhs.startswith(_TOPIC_SCHEME) else lhs
        remap = cls(match, replacement, node)
        remap.check()
        return remap

    def check(self) -> None:
        """Refuse a rule rcl would refuse (bad names on either side, a relative namespace)."""
        what = f"remap rule {self}"
        try:
            if self.match in _NODE_NAME_KEYS:
                validate_node_name(self.replacement)
            elif self.match == _NAMESPACE_KEY:
                if not self.replacement.startswith("/"):
                    raise ValidationError(f"namespace {self.replacement!r}: must be fully qualified ('/...')")
                validate_namespace(self.replacement)
            else:
                validate_topic_name(self.match)
                validate_topic_name(self.replacement)
        except ValidationError as exc:
            raise ValidationError(f"{what}: {exc}") from None

    def applies_to(self, node: str) -> bool:
        """Whether this rule is for ``node`` (a rule without a node prefix is for every node)."""
        return self.node is None or self.node == node

    def __str__(self) -> str:
        return f"{self.node + ':' if self.node else ''}{self.match}:={self.replacement}"


def _as_remap(rule: str | Remap | tuple[str, str]) -> Remap:
    if isinstance(rule, Remap):
        return rule
    if isinstance(rule, tuple) and len(rule) == 2 and all(isinstance(x, str) for x in rule):
        remap = Remap(*rule)  # launch's remappings=[(from, to)]
        remap.check()
        return remap
    return Remap.parse(rule)


def parse_remaps(rules: Iterable[str | Remap | tuple[str, str]] | Mapping[str, str] | None) -> tuple[Remap, ...]:
    """Rules from 'from:=to' strings, (from, to) pairs as launch takes them, Remap objects or a mapping.

    The order is kept: the first matching rule wins.
    """
    if rules is None:
        return ()
    if isinstance(rules, str):
        raise ValidationError(f"remap rules: expected a list of rules, got the string {rules!r}")
    items = rules.items() if isinstance(rules, Mapping) else rules
    return tuple(_as_remap(rule) for rule in items)


def remaps_from_ros_args(argv: Sequence[str]) -> tuple[Remap, ...]:
    """The ``-r``/``--remap`` rules of the ``--ros-args`` part of a command line.

    Only remapping is read; other ROS arguments (``-p``, ``--params-file``, ``--log-level``...) are
    skipped with their value. A ``-r`` without a rule is refused.
    """
    out: list[Remap] = []
    in_ros_args = False
    items = iter(argv)
    takes_value = {"-p", "--param", "--params-file", "--log-level", "--log-config-file", "-e", "--enclave"}
    for arg in items:
        if arg == "--ros-args":
            in_ros_args = True
        elif arg == "--":
            in_ros_args = False
        elif in_ros_args and arg in ("-r", "--remap"):
            rule = next(items, None)
            if rule is None:
                raise ValidationError(f"{arg}: expects a remap rule 'from:=to' after it")
            out.append(Remap.parse(rule))
        elif in_ros_args and arg in takes_value:
            next(items, None)
    return tuple(out)


@dataclass(frozen=True)
class NodeIdentity:
    """A node's final name and namespace, after ``__node``/``__ns`` rules."""

    name: str
    namespace: str


def node_identity(node: str, namespace: str = ROOT_NAMESPACE, remaps: Iterable[Remap] = ()) -> NodeIdentity:
    """Apply the first ``__node``/``__name`` and the first ``__ns`` rule for ``node`` (by its given name)."""
    validate_node_name(node)
    name, ns = node, validate_namespace(namespace)
    rules = [r for r in remaps if r.applies_to(node)]
    renamed = next((r for r in rules if r.match in _NODE_NAME_KEYS), None)
    moved = next((r for r in rules if r.match == _NAMESPACE_KEY), None)
    if renamed is not None:
        name = renamed.replacement
    if moved is not None:
        ns = validate_namespace(moved.replacement)
    return NodeIdentity(name, ns)


def resolve_topic_name(name: str, node: str, namespace: str = ROOT_NAMESPACE,
                       remaps: Iterable[Remap] = ()) -> str:
    """What rcl resolves ``name`` to for ``node`` in ``namespace`` under ``remaps`` (already final).

    ``node`` and ``namespace`` are the node's final identity (see :func:`node_identity`), which is
    also what a ``node:`` prefix is compared with, as in rcl.
    """
    expanded = expand_topic_name(name, node, namespace)
    for rule in remaps:
        if rule.match in _NODE_NAME_KEYS or rule.match == _NAMESPACE_KEY or not rule.applies_to(node):
            continue
        if expand_topic_name(rule.match, node, namespace) == expanded:
            return expand_topic_name(rule.replacement, node, namespace)
    return expanded


@functools.lru_cache(maxsize=4096)  # called per replayed message; a recording has few names
def recorded_topic_name(name: str) -> str:
    """A topic name read from a recording, fully qualified: a relative name is under the root namespace.

    rosbag2 stores fully qualified names; our older recordings stored relative ones. A private
    ('~') or substituted name cannot be resolved without its node and is refused.
    """
    if not isinstance(name, str) or not name:
        raise ValidationError(f"recorded topic name {name!r}: must be a non-empty string")
    if name.startswith("~") or "{" in name:
        raise ValidationError(f"recorded topic name {name!r}: a private or substituted name has no node to "
                              "resolve against")
    full = root_qualified(name)
    _check_full_name(full, f"recorded topic name {name!r}")
    return full
