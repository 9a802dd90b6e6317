# Owned by the CLI work: the `dyadic` command-line program.
