"""What the build-time embedders share (api/tools/openapi_to_cpp.py, server/tools/web_page_to_cpp.py):
bytes as a C++ char array initialiser, and the generated source written whole or not at all.

A char array, not a string literal: compilers cap string literals (MSVC at 64 KiB)."""
import os


def char_array(name, data, what):
    """`constexpr char NAME[] = {...};` holding `data` and a terminating NUL."""
    rows = ["    " + ",".join(str(b) for b in data[start:start + 24]) + "," for start in range(0, len(data), 24)]
    return (f"// {len(data)} bytes of {what} and a terminating NUL.\n"
            f"constexpr char {name}[] = {{\n" + "\n".join(rows) + "\n    0};\n")


def write_source(path, source):
    """Writes through a temporary file, so that an interrupted build leaves no half a source."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    temporary = path + ".tmp"
    with open(temporary, "w", encoding="ascii") as f:
        f.write(source)
    os.replace(temporary, path)
