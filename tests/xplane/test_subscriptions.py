"""The link's subscriptions and liveness as a state machine, without sockets: a fake clock (plain
numbers handed to it), RREF replies built with the codec's message types, and the requests read
off its queue.  Batching within X-Plane's per-frame limit, re-subscription on silence, on a clock
going back and for a silent index, stale and back, unsubscription on close, temporary read-backs,
the reply rate; and the version probe."""

from __future__ import annotations

import pytest

from xplane import facts
from xplane.messages import RrefReply, RrefRequest
from xplane.subscriptions import CLOCK_PATH, TEMP_INDEX_BASE, RequestQueue, Subscriptions
from xplane.version_probe import CLOCK_INDEX, VERSION_INDEX, VersionProbe

PATHS = [CLOCK_PATH] + [f"sim/test/dataref_{k}" for k in range(1, 120)]
STALE_S = 1.0


def machine(paths: list[str] = PATHS, *, batch: tuple[int, float] = (100, 0.1), freq_hz: int = 30) -> tuple[Subscriptions, RequestQueue]:
    q = RequestQueue(*batch)
    return Subscriptions(paths, freq_hz=freq_hz, stale_after_s=STALE_S, queue=q, peer="X-Plane 12 at 127.0.0.1:49000"), q


def drain(q: RequestQueue, t: float, *, until: float | None = None, step: float = 0.01) -> list[tuple[float, RrefRequest]]:
    """Everything the queue hands out from ``t`` on (polled every ``step``), with the time it went."""
    out: list[tuple[float, RrefRequest]] = []
    end = until if until is not None else t + 10.0
    while t <= end and (len(q) or until is not None):
        out += [(t, r) for r in q.take(t)]
        t = round(t + step, 9)
    return out


def reply(*indexes: int, value: float = 1.0) -> RrefReply:
    return RrefReply(values=tuple((i, value) for i in indexes))


def everything(subs: Subscriptions, clock: float = 10.0) -> RrefReply:
    """A reply of every index (the clock index, 1, reads ``clock``)."""
    return RrefReply(values=((1, clock),) + tuple((i, 0.0) for i in range(2, len(subs) + 1)))


def up(subs: Subscriptions, q: RequestQueue, t: float = 0.0) -> None:
    subs.subscribe(t)
    drain(q, t)
    assert [e.kind for e in subs.receive(everything(subs), t + 0.5)] == ["up"]


# ------------------------------------------------------------------------------- subscribing
def test_subscriptions_go_out_in_batches_within_the_frame_limit() -> None:
    """Oracle: facts max_rref_requests_per_frame (X-Plane queues about 148 RREF requests a frame)
    and rref_batch (100 every 0.1 s, S1): 120 subscriptions leave as 100 then 20 a gap later, so no
    X-Plane frame (1/60 s, or a slow 1/20 s) sees more than 148; indexes 1..n in the order given."""
    subs, q = machine()
    subs.subscribe(0.0)
    sent = drain(q, 0.0)
    assert [r.index for _, r in sent] == list(range(1, len(PATHS) + 1))
    assert [r.dataref for _, r in sent] == PATHS and {r.freq_hz for _, r in sent} == {30}
    times = sorted({t for t, _ in sent})
    assert [sum(1 for t, _ in sent if t == u) for u in times] == [100, 20]
    assert times[1] - times[0] == pytest.approx(0.1)
    limit = facts.fact("max_rref_requests_per_frame")
    for frame_s in (1 / 60, 1 / 20):
        assert max(sum(1 for t, _ in sent if u <= t < u + frame_s) for u in times) <= limit


def test_a_newer_request_replaces_a_waiting_one() -> None:
    """Oracle: fact rref_same_key_replaces: one subscription per index, so a request still waiting
    is replaced by a newer one for that index (freq 0 after a subscribe sends only the freq 0)."""
    q = RequestQueue(2, 0.1)
    q.put(RrefRequest(freq_hz=30, index=1, dataref="a"))
    q.put(RrefRequest(freq_hz=30, index=2, dataref="b"))
    q.put(RrefRequest(freq_hz=0, index=1, dataref="a"))
    assert [(r.index, r.freq_hz) for r in q.take(0.0)] == [(2, 30), (1, 0)]
    assert len(q) == 0 and q.next_due() is None


# ---------------------------------------------------------------------------------- liveness
def test_no_reply_yet_resubscribes_until_x_plane_answers() -> None:
    """Oracle: UDP loses datagrams and X-Plane may not be up yet: while nothing has come back the
    subscriptions are sent again every max(stale_after_s, 0.5 s), and the first reply is 'up'."""
    subs, q = machine()
    subs.subscribe(0.0)
    drain(q, 0.0)
    assert subs.state == "connecting"
    assert subs.tick(0.9) == [] and len(q) == 0
    assert subs.tick(1.0) == [] and len(q) == len(PATHS) and subs.resubscribes == 1
    drain(q, 1.0)
    events = subs.receive(reply(5), 1.3)
    assert [e.kind for e in events] == ["up"] and "link up (120 datarefs at 30 Hz)" in events[0].text
    assert subs.state == "up" and subs.t_last_packet == 1.3


def test_a_reply_for_other_indexes_is_not_a_sign_of_life() -> None:
    """Oracle: the link's own request list: a reply that carries none of its indexes (a late one
    for the version probe, unsubscribed just before) says nothing about its subscriptions, so
    the link stays 'connecting' until one of them is answered."""
    subs, q = machine(PATHS[:3])
    subs.subscribe(0.0)
    assert subs.receive(reply(CLOCK_INDEX, value=5.0), 0.1) == [] and subs.state == "connecting"
    assert [e.kind for e in subs.receive(reply(CLOCK_INDEX, 2), 0.2)] == ["up"]


def test_silence_makes_the_link_stale_and_a_reply_brings_it_back() -> None:
    """Oracle: the X-Plane issue (stale after a timeout, re-subscribe after X-Plane restarts: it
    forgets every subscription): no packet for stale_after_s -> 'stale' and every subscription
    again, then again every max(stale_after_s, 0.5 s) while silent; the next reply -> 'back', with
    the length of the silence."""
    subs, q = machine()
    up(subs, q)
    assert subs.tick(1.5) == []  # 1.0 s after the reply at 0.5: not yet
    stale = subs.tick(1.51)
    assert [e.kind for e in stale] == ["stale"] and stale[0].text == "X-Plane silent for 1.0 s: link stale"
    assert subs.state == "stale" and len(q) == len(PATHS)
    drain(q, 1.51)
    assert subs.tick(2.4) == [] and len(q) == 0
    subs.tick(2.52)
    assert len(q) == len(PATHS) and subs.resubscribes == 2
    back = subs.receive(reply(7), 3.0)
    assert [e.kind for e in back] == ["back"] and back[0].text == "X-Plane back after 2.5 s without a packet: link up"
    assert subs.stats(3.0)["resubscribes"] == 2
    assert subs.state == "up" and subs.receive(reply(7), 3.1) == []


def test_x_plane_clock_going_back_resubscribes_everything() -> None:
    """Oracle: the X-Plane issue (a restart: its clock, sim/time/total_running_time_sec, starts
    again and it forgets the subscriptions): the clock going back by more than 1 s is 'restarted'
    and every subscription is sent again; a jitter of less than 1 s is not."""
    subs, q = machine()
    up(subs, q)
    assert subs.receive(everything(subs, clock=11.0), 0.6) == []
    assert subs.receive(everything(subs, clock=10.2), 0.7) == [] and len(q) == 0
    events = subs.receive(everything(subs, clock=0.5), 0.8)
    assert [e.kind for e in events] == ["restarted"]
    assert events[0].text == "X-Plane's clock went back from 10.2 s to 0.5 s (restarted?): re-subscribing"
    assert len(q) == len(PATHS) and subs.resubscribes == 1


def test_a_silent_index_is_requested_again() -> None:
    """Oracle: X-Plane drops requests beyond its per-frame queue (fact max_rref_requests_per_frame),
    so an index can stay silent while the others reply: after max(2 stale_after_s, 3 / freq) it
    alone is requested again."""
    subs, q = machine(PATHS[1:11])  # no clock among them
    up(subs, q)
    t = 0.5
    while t < 2.6:  # everything but index 4 replies at 10 Hz
        t = round(t + 0.1, 6)
        subs.receive(reply(*[i for i in range(1, 11) if i != 4]), t)
        subs.tick(t)
    sent = drain(q, t)
    assert [r.index for _, r in sent] == [4] and subs.state == "up" and subs.resubscribes == 1


def test_close_unsubscribes_everything_and_then_is_quiet() -> None:
    """Oracle: the X-Plane issue (unsubscribe on exit, rate 0) and pyXPUDPServer #7 in the note
    (subscriptions left behind pile up): close sends freq 0 for every index, the temporary ones
    too; afterwards neither time nor replies make it send anything."""
    subs, q = machine(PATHS[:5])
    up(subs, q)
    temp = subs.add_temporary("sim/test/read_back", 20)
    subs.close()
    sent = drain(q, 1.0)
    assert sorted((r.index, r.freq_hz) for _, r in sent) == [(i, 0) for i in range(1, 6)] + [(temp, 0)]
    assert subs.state == "closed"
    assert subs.tick(10.0) == [] and subs.receive(reply(1), 10.0) == [] and len(q) == 0


def test_temporary_subscriptions_for_read_backs() -> None:
    """Oracle: the link's write confirmation (docs/xplane.md: a temporary RREF at 20 Hz, dropped
    afterwards): temporary indexes start at TEMP_INDEX_BASE, never clash with the subscriptions,
    and dropping one sends its freq 0."""
    subs, q = machine(PATHS[:3])
    a, b = subs.add_temporary("x/a", 20), subs.add_temporary("x/b", 20)
    assert (a, b) == (TEMP_INDEX_BASE, TEMP_INDEX_BASE + 1) and subs.index_of("x/a") is None and subs.index_of(PATHS[1]) == 2
    subs.drop_temporary(a)
    subs.drop_temporary(a)  # twice: nothing more
    assert [(r.index, r.freq_hz, r.dataref) for _, r in drain(q, 0.0)] == [(b, 20, "x/b"), (a, 0, "x/a")]


def test_rate_and_loss_of_the_reference_index() -> None:
    """Oracle: arithmetic: replies every 1/30 s for 2 s measure 30 Hz and no loss; then every
    other one lost gives 15 Hz and 50 % loss against the 30 Hz asked."""
    subs, q = machine(PATHS[:3])
    subs.subscribe(0.0)
    for k in range(61):
        subs.receive(reply(1, 2, 3), k / 30.0)
    st = subs.stats(2.0)
    assert st["rate_hz"] == pytest.approx(30.0, abs=1.0) and st["loss_pct"] == pytest.approx(0.0, abs=4.0)
    for k in range(62, 122, 2):
        subs.receive(reply(1, 2, 3), k / 30.0)
    st = subs.stats(4.0)
    assert st["rate_hz"] == pytest.approx(15.0, abs=1.0) and st["loss_pct"] == pytest.approx(50.0, abs=4.0)
    assert st["last_packet_age_s"] == pytest.approx(4.0 - 120 / 30.0) and st["state"] == "up"


# ------------------------------------------------------------------------------ version probe
@pytest.mark.parametrize(("fifth", "internal", "version"), [(b"O", None, 10), (b",", 115501.0, 11), (b",", 120100.0, 12)])
def test_version_probe(fifth: bytes, internal: float | None, version: int) -> None:
    """Oracle: facts header_byte.RREF.* ('RREFO' is X-Plane 10, 'RREF,' 11 and 12) and the note
    section 4 (sim/version/xplane_internal_version is xxyyzz: 115501 = 11.55r1, 120100 = 12.1.0)."""
    probe = VersionProbe()
    assert [r.index for r in probe.requests(0.0)] == [VERSION_INDEX, CLOCK_INDEX] and probe.requests(0.3) == []
    assert probe.verdict(0.3) is None
    probe.receive(fifth, reply(CLOCK_INDEX, value=12.0), 0.4)
    if internal is not None:
        probe.receive(fifth, reply(VERSION_INDEX, value=internal), 0.4)
    assert probe.verdict(0.4) == (version, None)
    assert {(r.index, r.freq_hz) for r in probe.stop_requests()} == {(VERSION_INDEX, 0), (CLOCK_INDEX, 0)}


def test_version_probe_without_the_version_dataref_takes_11() -> None:
    """Oracle: facts.py: 'RREF,' is X-Plane 11 or 12, and only 12's internal version would say 12:
    an X-Plane that answers the clock but not the version dataref for 1 s is taken as 11 (a
    'version' event says so); the probes are re-sent every 0.5 s until then."""
    probe = VersionProbe()
    probe.requests(0.0)
    assert len(probe.requests(0.6)) == 2
    probe.receive(b",", reply(CLOCK_INDEX, value=3.0), 0.7)
    assert probe.verdict(1.6) is None
    verdict = probe.verdict(1.71)
    assert verdict is not None and verdict[0] == 11 and verdict[1] is not None and verdict[1].kind == "version"
