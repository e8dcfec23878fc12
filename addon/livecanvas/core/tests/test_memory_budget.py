import pytest

from core import memory_budget
from core.errors import LiveCanvasError

GIB = 2 ** 30


def test_work_over_80_percent_of_available_memory_is_refused_naming_the_limit():
    memory_budget.check(7 * GIB, "a frame", "smaller", environ={}, available=10 * GIB)  # 7 < 8: fine
    with pytest.raises(LiveCanvasError) as caught:
        memory_budget.check(9 * GIB, "a 16384 x 16384 render", "render it smaller", environ={}, available=10 * GIB)
    assert str(caught.value) == ("a 16384 x 16384 render would need about 9.0 GiB of memory, more than LiveCanvas may "
                                 "take (8.0 GiB: 80 % of the 10.0 GiB this machine has available); render it smaller")


def test_the_environment_sets_the_limit_for_a_farm():
    env = {memory_budget.ENVIRONMENT: "2.5"}
    memory_budget.check(2 * GIB, "x", "y", environ=env, available=1)  # the variable wins over the machine
    with pytest.raises(LiveCanvasError, match=r"\(2\.5 GiB: LIVECANVAS_MEMORY_LIMIT_GB=2\.5\)"):
        memory_budget.check(3 * GIB, "x", "y", environ=env, available=100 * GIB)
    for bad in ("lots", "0", "-1"):
        with pytest.raises(LiveCanvasError, match="LIVECANVAS_MEMORY_LIMIT_GB must be"):
            memory_budget.check(1, "x", "y", environ={memory_budget.ENVIRONMENT: bad})


def test_this_machine_says_how_much_it_has():
    available = memory_budget.available_bytes()
    assert available is None or available > 0
