"""A generated section of a tracked document: the text between two marker lines, rewritten by a
script's --write and checked (stale or missing markers are problems) otherwise."""


def update(path, begin, end, text, write):
    """Puts `text` between `begin` and `end` in the file at `path` when `write`; returns the problems."""
    doc = open(path).read()
    if begin not in doc or end not in doc:
        return [f"{path}: the markers of the generated section are missing ({begin} ... {end})"]
    new = doc[:doc.index(begin) + len(begin)] + "\n" + text + doc[doc.index(end):]
    if write:
        open(path, "w").write(new)
        return []
    return [] if new == doc else [f"{path}: the generated section is stale"]
