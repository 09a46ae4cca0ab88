"""The simulation daemon: a paced real-time loop around a state source, serving clients over the
wire protocol of :mod:`ftelab.wire` (``docs/protocol.md``)."""
