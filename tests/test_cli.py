import subprocess
import sys

from screwlfd_drake.cli import main


def test_no_command_prints_help_and_fails(capsys):
    assert main([]) == 2
    assert "COMMAND" in capsys.readouterr().out


def test_console_script_is_installed():
    out = subprocess.run([sys.executable, "-m", "screwlfd_drake.cli", "--help"],
                         capture_output=True, text=True)
    assert out.returncode == 0
    assert "learn" in out.stdout
