"""The package as editors see it: the type stubs name what the extension defines, and every
public call has a docstring."""

import ast
import inspect
import pathlib

import sulky
from sulky import _sulky

STUB = pathlib.Path(_sulky.__file__).with_name("_sulky.pyi")
if not STUB.exists():  # an editable install keeps the stub beside the sources
    STUB = pathlib.Path(__file__).resolve().parents[1] / "sulky" / "_sulky.pyi"


def stub_names():
    tree = ast.parse(STUB.read_text())
    classes, functions = {}, set()
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            members = set()
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    members.add(item.name)
                elif isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name):
                    members.add(item.target.id)
            classes[node.name] = members
        elif isinstance(node, ast.FunctionDef):
            functions.add(node.name)
    return classes, functions


def runtime_members(cls):
    return {n for n in dir(cls) if not n.startswith("_")}


def test_the_stubs_name_every_class_and_member_of_the_extension():
    classes, functions = stub_names()
    runtime_classes = {n for n, v in vars(_sulky).items() if inspect.isclass(v)}
    assert set(classes) == runtime_classes
    for name, members in classes.items():
        cls = getattr(_sulky, name)
        public = {m for m in members if not m.startswith("_")}
        if issubclass(cls, BaseException):
            # Exceptions carry their attributes per instance (ModelError's location).
            continue
        assert public == runtime_members(cls), name
    runtime_functions = {n for n, v in vars(_sulky).items() if callable(v) and not inspect.isclass(v)}
    assert functions == runtime_functions


def test_every_public_call_is_documented():
    for name in sulky.__all__:
        value = getattr(sulky, name)
        if inspect.isclass(value):
            assert value.__doc__, name
            for member in runtime_members(value):
                if issubclass(value, BaseException):
                    continue
                assert getattr(value, member).__doc__, f"{name}.{member}"
    assert sulky.signal.analyse.__doc__
