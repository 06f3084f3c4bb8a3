"""The text progress bar: one self-overwriting line, the final count shown once, silent when disabled."""

import io

from jaxcorr.progress import Progress


def test_progress_line_and_silence():
    out = io.StringIO()
    bar = Progress(4, "sweep", stream=out, every=0.0)
    for i in range(1, 5):
        bar.update(i)
    bar.close()
    text = out.getvalue()
    assert text.count("4/4") == 1 and text.endswith("\n") and text.count("\n") == 1
    assert "\r" in text and "sweep [" in text
    quiet = io.StringIO()
    off = Progress(4, stream=quiet, enabled=False)
    off.update(2)
    off.close()
    assert quiet.getvalue() == ""
