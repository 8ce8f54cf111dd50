"""The API and the generated messages share one package; importing the messages stays cheap."""
import subprocess
import sys


def test_messages_and_api_in_one_package():
    code = ("import sys, aerial_phri, aerial_phri.msg, aerial_phri.cfg.AdmittanceConfig; "
            "assert 'aerial_phri._core' not in sys.modules, 'the messages must not load the compiled module'; "
            "assert aerial_phri.msg.RotorSpeeds; "
            "print(aerial_phri.Scenario, aerial_phri.VehicleModel); "
            "assert 'aerial_phri._core' in sys.modules")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr


def test_unknown_name_is_an_attribute_error():
    import aerial_phri
    try:
        aerial_phri.Scenari
    except AttributeError as e:
        assert "Scenari" in str(e)
    else:
        raise AssertionError("no AttributeError")
