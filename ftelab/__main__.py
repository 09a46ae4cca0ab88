from ftelab.cli import entry

entry()
