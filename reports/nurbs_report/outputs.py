"""The report's folder: every file written to a temporary name beside its target and renamed
when complete, so a failed run never leaves half a file; the files it replaced are named."""
import os
import tempfile

# mkstemp makes 0600 files: the report's files get the mode the umask gives a new file.
_UMASK = os.umask(0)
os.umask(_UMASK)
FILE_MODE = 0o666 & ~_UMASK


class OutputDir:
    def __init__(self, path):
        self.path = path
        self.replaced = []  # names of files that existed before this run wrote them
        self.written = set()  # names this run wrote: rewriting one of its own replaces nothing

    def write(self, name, data):
        """Writes bytes or text to DIR/name."""
        target = os.path.join(self.path, name)
        if os.path.lexists(target) and name not in self.replaced and name not in self.written:
            self.replaced.append(name)
        self.written.add(name)
        fd, tmp = tempfile.mkstemp(dir=self.path, prefix=f".{name}.", suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as f:
                f.write(data.encode() if isinstance(data, str) else data)
                os.fchmod(f.fileno(), FILE_MODE)
            os.replace(tmp, target)
        except BaseException:
            os.unlink(tmp)
            raise
        return target

    def replaced_note(self):
        """One line naming the files replaced, or None."""
        if not self.replaced:
            return None
        shown = ", ".join(self.replaced[:8]) + (f" and {len(self.replaced) - 8} more" if len(self.replaced) > 8 else "")
        return f"nurbs-report: replaced {len(self.replaced)} existing file(s) in {self.path}: {shown}"
