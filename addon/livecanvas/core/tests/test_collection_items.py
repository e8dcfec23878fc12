from core.collection_items import active_after_removal, index_to_remove


class Operator:
    """What index_to_remove reads of an operator: its `index` and its report()."""

    def __init__(self, index):
        self.index, self.reports = index, []

    def report(self, kind, message):
        self.reports.append((kind, message))


def test_minus_one_names_the_default_item_and_others_name_themselves():
    assert index_to_remove(Operator(-1), ["a", "b", "c"], 1, "handle") == 1
    assert index_to_remove(Operator(2), ["a", "b", "c"], 1, "handle") == 2


def test_a_missing_item_is_an_error_in_words():
    op = Operator(3)
    assert index_to_remove(op, ["a", "b", "c"], 0, "particle pass") is None
    assert op.reports == [({"ERROR"}, "no particle pass 3")]
    op = Operator(-1)
    assert index_to_remove(op, [], -1, "feature line") is None
    assert op.reports == [({"ERROR"}, "no feature line -1")]


def test_the_active_item_stays_active_unless_it_is_the_one_removed():
    # items a b c d, c (2) active
    assert active_after_removal(2, 0, 3) == 1  # a went: c is now at 1
    assert active_after_removal(2, 3, 3) == 2  # d went: c stays at 2
    assert active_after_removal(2, 2, 3) == 1  # c went: b, the one before it, takes over
    assert active_after_removal(0, 0, 3) == 0  # the first went: the new first
    assert active_after_removal(0, 0, 0) == 0  # nothing left
