"""ftelab: the application shell: the command line (:mod:`ftelab.cli`), the headless runs, the
real-time daemon (:mod:`ftelab.daemon`), its wire protocol (:mod:`ftelab.wire`) and client library
(:mod:`ftelab.client`), and the joystick inputs."""

__version__ = "0.1.0"
