"""The panel's protocol and access rules (hexa_panel.protocol), without a server: what the page may send, and who
may command.
"""
from __future__ import annotations

import json

import pytest
from hypothesis import given
from hypothesis import strategies as st

from hexa_panel.protocol import ACTIONS, EDITABLE_NODES, MAX_MESSAGE, Access, ProtocolError, parse_request


def test_valid_requests_parse_to_what_they_ask():
    r = parse_request(json.dumps({"op": "action", "action": "zero_ft", "id": 7, "token": "t"}))
    assert (r.op, r.action, r.id, r.token, r.commands) == ("action", "zero_ft", 7, "t", True)
    r = parse_request(json.dumps({"op": "set_parameter", "node": "/motor_1_pid", "name": "kp", "value": 1.5}))
    assert (r.node, r.name, r.value, r.commands) == ("/motor_1_pid", "kp", 1.5, True)
    assert parse_request('{"op": "list_parameters"}').commands is False


@pytest.mark.parametrize("text, reason", [
    ("not json", "not JSON"),
    ("[1, 2]", "must be a JSON object"),
    ('{"op": "launch_missiles"}', "unknown op"),
    ('{"op": "action", "action": "self_destruct"}', "unknown action"),
    ('{"op": "action", "action": "zero_ft", "id": -1}', "id must be"),
    ('{"op": "action", "action": "zero_ft", "id": true}', "id must be"),
    ('{"op": "action", "action": "zero_ft", "token": 5}', "token must be a string"),
    ('{"op": "set_parameter", "node": "/hexa_plant", "name": "backend", "value": "x"}', "not editable"),
    ('{"op": "set_parameter", "node": "/motor_1_pid", "name": "kp; rm -rf", "value": 1}', "not a ROS parameter"),
    ('{"op": "set_parameter", "node": "/motor_1_pid", "name": "kp", "value": NaN}', "must be finite"),
    ('{"op": "set_parameter", "node": "/motor_1_pid", "name": "kp", "value": [1, 2]}', "a value is a number"),
    ('{"op": "set_parameter", "node": "/motor_1_pid", "name": "kp", "value": null}', "a value is a number"),
])
def test_malformed_requests_are_refused_with_the_reason(text, reason):
    with pytest.raises(ProtocolError, match=reason):
        parse_request(text)


def test_an_oversized_message_is_refused():
    with pytest.raises(ProtocolError, match=f"at most {MAX_MESSAGE}"):
        parse_request(json.dumps({"op": "list_parameters", "pad": "x" * MAX_MESSAGE}))


@given(st.text(max_size=300) | st.binary(max_size=300))
def test_any_message_parses_or_is_refused_with_a_protocol_error(text):
    try:
        request = parse_request(text)
    except ProtocolError:
        return
    assert request.op in ("action", "set_parameter", "list_parameters")
    assert request.op != "action" or request.action in ACTIONS
    assert request.op != "set_parameter" or request.node in EDITABLE_NODES


def test_loopback_needs_no_token_and_refuses_other_hosts_and_origins():
    access = Access("127.0.0.1", 8080)
    assert not access.token_required and access.token == ""
    command = parse_request('{"op": "action", "action": "zero_ft"}')
    assert access.check_command(command) is None
    assert access.check_host("127.0.0.1:8080") is None and access.check_host("localhost:8080") is None
    assert "not this panel" in access.check_host("attacker.example:8080")     # DNS rebinding
    assert "not this panel" in access.check_host(None)
    assert access.check_origin("http://127.0.0.1:8080", "127.0.0.1:8080") is None
    assert "not this panel's page" in access.check_origin("http://attacker.example", "127.0.0.1:8080")
    assert "not this panel's page" in access.check_origin(None, "127.0.0.1:8080")


def test_off_loopback_every_command_needs_the_token_and_reads_do_not():
    access = Access("0.0.0.0", 8080)
    assert access.token_required and len(access.token) >= 16          # a new random token
    assert Access("0.0.0.0", 8080).token != access.token
    assert access.check_host("robot-pc.lan:8080") is None               # a wildcard bind: any name
    for text in ('{"op": "action", "action": "estop"}',
                 '{"op": "set_parameter", "node": "/motor_1_pid", "name": "kp", "value": 1.0}'):
        assert "needs the panel's token" in access.check_command(parse_request(text))
        wrong = json.loads(text) | {"token": access.token + "x"}
        assert "needs the panel's token" in access.check_command(parse_request(json.dumps(wrong)))
        right = json.loads(text) | {"token": access.token}
        assert access.check_command(parse_request(json.dumps(right))) is None
    assert access.check_command(parse_request('{"op": "list_parameters"}')) is None
    given_token = Access("192.168.1.5", 8080, token="s3cret")
    assert given_token.token == "s3cret" and given_token.check_host("192.168.1.5:8080") is None
    assert given_token.check_host("127.0.0.1:8080") is not None
