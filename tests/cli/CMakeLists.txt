# CLI tests (see tests/cli)
