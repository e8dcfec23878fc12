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


def test_a_two_million_vertex_mesh_is_refused_where_it_would_not_fit():
    square = [[0, 0], [100, 0], [100, 100], [0, 100]]
    small = {memory_budget.ENVIRONMENT: "1.5"}
    memory_budget.check_mesh([square], {"vertex_budget": 1_000_000}, environ=small)  # ~1 GiB: fits
    with pytest.raises(LiveCanvasError, match=r"a mesh of about 2,000,000 vertices would need about 1\.9 GiB"):
        memory_budget.check_mesh([square], {"vertex_budget": 2_000_000}, environ=small)
    # By density: 200 per unit on 100 x 100 is the same 2 million.
    with pytest.raises(LiveCanvasError, match="use a lower density or vertex budget"):
        memory_budget.check_mesh([square], {"density": 200.0}, environ=small)
    assert memory_budget.outline_area([square, [[10, 10], [20, 10], [20, 20]]]) == 10000 + 50


def test_a_16k_image_is_refused_where_it_would_not_fit():
    with pytest.raises(LiveCanvasError, match=r"image 'scan' \(16384 x 16384 px\) would need about 12\.0 GiB"):
        memory_budget.check_image(16384, 16384, "scan", environ={memory_budget.ENVIRONMENT: "8"})
    memory_budget.check_image(4096, 4096, "scan", environ={memory_budget.ENVIRONMENT: "8"})
