"""Exclusive command ownership (hexa_msgs_py.ownership): the latch a second publisher on a command topic sets."""
from hexa_msgs_py.ownership import CommandOwnership

TOPICS = [f"/motor_{i}/command" for i in range(1, 7)]


def who(index):
    return ["motor_pid", "intruder"]


def test_one_publisher_per_topic_is_accepted():
    own = CommandOwnership(TOPICS)
    assert all(own.accept(i, 1, who) for i in range(6))
    assert own.conflict == "" and own.refused == 0


def test_a_second_publisher_latches_every_motor_until_released():
    own = CommandOwnership(TOPICS)
    assert not own.accept(2, 2, who)
    assert "/motor_3/command has 2 publishers (motor_pid, intruder)" in own.conflict
    # every topic is refused now, also with one publisher
    assert not any(own.accept(i, 1, who) for i in range(6))
    assert own.refused == 7
    done, why = own.release([1, 1, 2, 1, 1, 1])
    assert not done and "/motor_3/command (2 publishers)" in why and own.conflict
    done, why = own.release([1] * 6)
    assert done and "released" in why and own.conflict == ""
    assert own.accept(2, 1, who)


def test_release_without_a_conflict_says_so():
    assert CommandOwnership(TOPICS).release([1] * 6) == (True, "no command conflict latched")
