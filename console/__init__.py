"""The Textual console (instructor / observer station).  It talks to the daemon only through the
wire protocol (:mod:`ftelab.client`); ``docs/console.md`` describes its screens and keys."""
