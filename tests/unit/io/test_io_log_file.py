"""log.txt under a full disk: the file keeps whole lines, the handler stops, nothing is printed."""

from __future__ import annotations

import errno
import logging

from aajet.io import attach_log_file, detach_log_file, log_file


def test_a_full_disk_cuts_log_txt_back_to_its_last_whole_line(tmp_path, monkeypatch, capsys):
    handler = attach_log_file(tmp_path)
    log = logging.getLogger("aajet.test_log")
    try:
        log.info("first line")
        log.info("second line")
        real = log_file._write

        def full(fd, data):
            real(fd, data[:7])  # part of the record reaches the disk, then it is full
            raise OSError(errno.ENOSPC, "No space left on device")

        monkeypatch.setattr(log_file, "_write", full)
        log.warning("this record does not fit")
        monkeypatch.setattr(log_file, "_write", real)
        log.info("after the failure: not written")
    finally:
        detach_log_file(handler)
    text = (tmp_path / "log.txt").read_text(encoding="utf-8")
    assert text.endswith("second line\n")
    assert text.count("\n") == 2 and "does not fit" not in text and "after" not in text
    assert isinstance(handler.failure, OSError) and handler.failure.errno == errno.ENOSPC
    captured = capsys.readouterr()
    assert "Logging error" not in captured.err and "Traceback" not in captured.err


def test_short_write_counts_as_a_failure(tmp_path, monkeypatch):
    handler = attach_log_file(tmp_path)
    log = logging.getLogger("aajet.test_log")
    try:
        log.info("kept")
        monkeypatch.setattr(log_file, "_write", lambda fd, data: len(data) - 1)
        log.info("short")
    finally:
        detach_log_file(handler)
    assert (tmp_path / "log.txt").read_text(encoding="utf-8").endswith("kept\n")
    assert handler.failure is not None
