"""Values with the precision their standard errors support (aajet.post.precision)."""

from aajet.post.precision import NOT_EVALUABLE, significant, with_error


def test_value_and_error_are_rounded_together_to_two_digits_of_the_error():
    assert with_error(94.3128, 0.8371, "m/s") == "94.31 ± 0.84 m/s"
    assert with_error(0.005758, 0.00398, "1/m") == "0.0058 ± 0.0040 1/m"
    assert with_error(12345.0, 678.0) == "12,340 ± 680"


def test_a_value_that_rounds_to_zero_has_no_sign():
    assert with_error(-1.1e-6, 4.0e-4, "1/m") == "0.00000 ± 0.00040 1/m"
    assert with_error(-0.0004, 0.03) == "0.000 ± 0.030"
    assert with_error(-0.04, 0.03) == "-0.040 ± 0.030"


def test_missing_values_are_not_evaluable():
    assert with_error(float("nan"), 1.0) == NOT_EVALUABLE
    assert significant(None) == NOT_EVALUABLE
    assert with_error(3.14159, None, "m") == "3.14 m"
