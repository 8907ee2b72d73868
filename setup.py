"""Build step: compile the generated C of ``generated/`` into ``runner/_quartercar``.

The shared library is loaded with ctypes (it is not a Python extension module);
setuptools' extension machinery is used only because it finds the compiler and
builds in place for editable installs. Package metadata lives in pyproject.toml.
"""

from pathlib import Path

from setuptools import Extension, setup

SOURCES = sorted(str(p) for p in Path("generated").glob("*.c"))

setup(
    ext_modules=[
        Extension(
            "runner._quartercar",
            sources=SOURCES,
            include_dirs=["generated"],
            # no FMA contraction: every kernel's lanes give the scalar functions' numbers
            extra_compile_args=["-std=c99", "-O3", "-fno-math-errno", "-ffp-contract=off"],
        )
    ]
)
