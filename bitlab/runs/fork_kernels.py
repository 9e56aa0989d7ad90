"""Kernels forked from a process that has done a notebook's imports: a sweep run's fresh kernel for a few
tenths of a CPU second instead of about three.

A kernel started the usual way is a new Python process that imports ipykernel and then, in its prewarm
(:mod:`bitlab.runs.warm_kernels`), the notebook's modules: about 3 CPU seconds for ``bitlab``, matplotlib,
pandas and scipy. A warm kernel hides that time behind the run before, but only while a core is free for it;
on two cores, a sweep of one-second runs spends as much CPU starting kernels as running notebooks.

A :class:`ForkServer` is a process started once per worker and notebook. It imports ipykernel and runs the
same prewarm, then waits. Each kernel is then a ``fork()`` of it (:class:`ForkedProvisioner`, the
provisioner of a :class:`jupyter_client.manager.KernelManager`):

* a process of its own, started for one run and never used again; it runs ipykernel's
  ``IPKernelApp`` on the command line, environment and working folder that jupyter_client gives a
  launched kernel, in a new session (an interrupt reaches it alone); its namespace is a new kernel's,
  its modules loaded, as in a warm kernel; NumPy's global generator is seeded afresh (Python's ``random``
  reseeds itself after a fork), but the kernels share the server's string-hash seed;
* the server reports the prewarm's warnings and which imported modules asked for the IPython shell
  (``get_ipython``, the builtin too, traced during the imports); a server whose imports warned (the run
  would not show the warning) or asked for the shell (there is none in the server: ipywidgets,
  ``tqdm.auto``) is not forked from, and the kernels are started the usual way; the modules of
  :data:`KERNEL_LIKE`, which only ask whether they run in a kernel, are told they do;
* it dies with the server (``PR_SET_PDEATHSIG``; the server also kills the kernels it has not collected
  when it exits), and the server exits when its worker closes its pipe, which a killed worker does too;
  a kernel that shuts down leaves through the interpreter's own exit (``atexit`` handlers run, files are
  closed); no signal goes to a kernel that has ended (its PID may be another process's by then: the
  process's start time is checked);
* the server's and its kernels' command lines name the sweep's kernel folder (:data:`MARKER`), so that
  :func:`bitlab.runs.warm_kernels.reap_kernels` finds them;
* Linux only (``os.fork``, ``/proc``, ``PR_SET_PDEATHSIG``), for kernel specs that run
  ``python -m ipykernel_launcher``; elsewhere, or with ``BITLAB_SWEEP_FORK=0``, :func:`fork_server` returns
  None and kernels start the usual way.
"""
from __future__ import annotations

import contextlib
import json
import os
import select
import signal
import subprocess
import sys
import time
import uuid

from jupyter_client.provisioning.local_provisioner import LocalProvisioner

__all__ = ["MARKER", "READY_TIMEOUT_S", "KERNEL_LIKE", "ForkServer", "ForkedProvisioner", "fork_server", "forked_manager"]

#: The argument naming a fork server (and, as their command line is its, its kernels), before the kernel folder.
MARKER = "--bitlab-fork-server"
#: Longest wait for the server's imports, or for one fork, before the kernel is started the usual way (s).
READY_TIMEOUT_S = 120.0
#: Modules that ask for the IPython shell when imported only to learn whether they run in a Jupyter kernel
#: (``hasattr(get_ipython(), "kernel")``); the server answers as a kernel would. pandas sets its
#: ``display.max_columns`` from the answer (20 in a kernel, 0 in a terminal).
KERNEL_LIKE = ["pandas.core.config_init"]

_SERVER = r'''
import builtins, json, os, signal, sys, traceback
if sys.path and sys.path[0] == "":
    del sys.path[0]                                   # as ipykernel_launcher does
signal.signal(signal.SIGINT, signal.SIG_IGN)          # the worker's Ctrl-C is the worker's
reply = os.fdopen(os.dup(1), "w")
os.dup2(2, 1)                                         # stray prints go to stderr, not into the replies
request = json.loads(sys.stdin.readline())
import ipykernel.kernelapp, ipykernel.ipkernel, ipykernel.zmqshell
import IPython, IPython.core.getipython as getipython
shell_of, asked, tracing = getipython.get_ipython, set(), [True]


class KernelLike:                                     # all these modules learn of a kernel's shell: it has a kernel
    kernel = None


def traced_get_ipython():                             # an import that asks for the shell would differ here
    if not tracing[0]:                                # kept by a module that did not call it during the imports
        return shell_of()
    caller = sys._getframe(1).f_globals.get("__name__", "?")
    if caller in request["kernel_like"]:
        return KernelLike()
    asked.add(caller)
    return shell_of()


IPython.get_ipython = getipython.get_ipython = builtins.get_ipython = traced_get_ipython
space = {}
try:
    exec(compile(request["prewarm"], "<bitlab prewarm>", "exec"), space)
    report = space.get("_bitlab_prewarm_result") or {"error": "no report"}
    report["asked_for_the_shell"] = sorted(asked)
except BaseException as exc:
    report = {"error": repr(exc)}
IPython.get_ipython = getipython.get_ipython = shell_of
del builtins.get_ipython
tracing[0] = False
space.clear()
reply.write(json.dumps({"ready": report}) + "\n")
reply.flush()
server, kernels = os.getpid(), set()


def reap():
    # the kernels that ended; until collected here their PIDs stay taken, so a PID in kernels is a kernel
    for pid in list(kernels):
        try:
            ended = os.waitpid(pid, os.WNOHANG)[0] == pid
        except ChildProcessError:
            ended = True
        if ended:
            kernels.discard(pid)


def kernel(order, synced):
    try:
        os.setsid()
        import ctypes
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)   # PR_SET_PDEATHSIG: die with the server
        if os.getppid() != server:
            os._exit(1)                               # the server died before the line above
        for sig in (signal.SIGCHLD, signal.SIGTERM):
            signal.signal(sig, signal.SIG_DFL)
        signal.signal(signal.SIGINT, signal.default_int_handler)
        if "numpy.random" in sys.modules:
            sys.modules["numpy.random"].seed()        # fresh entropy, as a new process's numpy has
        if "shutil" in sys.modules:                   # folders the server's imports made (matplotlib's config
            import atexit                             # folder where HOME is not writable) are the server's
            atexit.unregister(sys.modules["shutil"].rmtree)
        os.write(synced, b"1")
        os.close(synced)
        null = os.open(os.devnull, os.O_RDONLY)
        os.dup2(null, 0)
        os.close(null)
        reply.close()
        os.chdir(order["cwd"])
        os.environ.clear()
        os.environ.update(order["env"])
        sys.argv = [os.path.join(os.path.dirname(os.path.dirname(ipykernel.__file__)), "ipykernel_launcher.py")]
        sys.argv += order["argv"]
    except BaseException:
        traceback.print_exc()
        os._exit(1)                                   # no kernel ran: nothing to clean up
    code = 0
    try:
        ipykernel.kernelapp.launch_new_instance(argv=order["argv"])
    except SystemExit as exc:
        code = exc.code
    except BaseException:
        traceback.print_exc()
        code = 1
    sys.exit(code)             # the interpreter's own exit (atexit, files closed), as a launched kernel's


try:
    while True:
        line = sys.stdin.readline()
        if not line:
            break                                     # the worker closed the pipe (or died)
        order = json.loads(line)
        reap()
        for stream in (sys.stdout, sys.stderr):      # nothing buffered here is printed again by every kernel
            stream.flush()
        wait, synced = os.pipe()
        try:
            pid = os.fork()
        except OSError as exc:                        # no kernel this time; the running ones are left alone
            os.close(wait)
            os.close(synced)
            reply.write(json.dumps({"error": repr(exc)}) + "\n")
            reply.flush()
            continue
        if pid == 0:
            os.close(wait)
            kernel(order, synced)
        os.close(synced)
        os.read(wait, 1)                              # the kernel is in its own session
        os.close(wait)
        kernels.add(pid)
        reply.write(json.dumps({"pid": pid}) + "\n")
        reply.flush()
finally:
    if os.getpid() == server:                         # not in a kernel leaving through sys.exit
        reap()
        for pid in kernels:
            try:
                os.kill(pid, signal.SIGKILL)
            except OSError:
                pass
'''


class ForkServer:
    """A process that has done a notebook's imports (``prewarm``) and forks a kernel for each run.

    Parameters
    ----------
    python : list of str
        The kernel spec's command line before ``-m ipykernel_launcher``: the interpreter and its options.
    env : dict
        The server's environment: the kernels' own (the worker's, the kernel spec's ``env``), read by
        modules when they are imported (the BLAS thread count, matplotlib's backend).
    cwd : str
        The server's working folder (the kernels get theirs from jupyter_client).
    prewarm : str
        The code a warm kernel runs (:func:`bitlab.runs.warm_kernels.prewarm_code`).
    folder : str
        The sweep's kernel folder, named on the server's command line after :data:`MARKER`.
    """

    def __init__(self, python: list, env: dict, cwd: str, prewarm: str, folder: str):
        self.report = None
        self.skip = len(python) + 2               # a kernel command's arguments start after -m ipykernel_launcher
        self.process = subprocess.Popen([*python, "-c", _SERVER, MARKER, str(folder)], stdin=subprocess.PIPE,
                                        stdout=subprocess.PIPE, env=env, cwd=cwd, start_new_session=True,
                                        text=True, bufsize=1)
        self.process.stdin.write(json.dumps({"prewarm": prewarm, "kernel_like": KERNEL_LIKE}) + "\n")
        self.process.stdin.flush()

    @property
    def pid(self) -> int:
        """The server's PID."""
        return self.process.pid

    def _reply(self, timeout: float):
        """The server's next line (dict), or None after ``timeout`` seconds or when it died."""
        out = self.process.stdout
        ready, _, _ = select.select([out], [], [], max(timeout, 0.0))
        line = out.readline() if ready else ""
        if not line:
            return None
        with contextlib.suppress(ValueError):
            return json.loads(line)
        return None

    def ready(self, timeout: float = 0.0) -> bool:
        """Whether the server's imports are done without a warning or an error (waits up to ``timeout`` s).

        Parameters
        ----------
        timeout : float
            Seconds to wait for the server's report, if it has not come yet.
        """
        if self.report is None and self.process.poll() is None:
            reply = self._reply(timeout)
            if reply is not None:
                self.report = reply.get("ready") or {"error": "no report"}
            elif self.process.poll() is not None:
                self.report = {"error": "the server exited"}
            elif timeout >= READY_TIMEOUT_S:      # stuck in its imports: given up, not waited for again
                self.report = {"error": f"no report in {timeout:g} s"}
                self.close()
        report = self.report
        return (bool(report) and "error" not in report and not report.get("warnings")
                and not report.get("asked_for_the_shell") and self.alive())

    def alive(self) -> bool:
        """Whether the server is running."""
        return self.process.poll() is None

    def pending(self) -> bool:
        """Whether the server is still doing its imports (neither ready nor found unusable)."""
        self.ready(0.0)
        return self.report is None and self.alive()

    def fork(self, argv: list, env: dict, cwd: str) -> int:
        """Fork one kernel and return its PID: ``TimeoutError`` when the server did not answer (it may still
        fork: start no other kernel on the same connection file), another ``OSError`` when it could not.

        Parameters
        ----------
        argv : list of str
            The kernel's arguments after ``python -m ipykernel_launcher`` (``-f`` and its connection file).
        env : dict
            The kernel's environment.
        cwd : str
            The kernel's working folder.
        """
        if not self.ready(READY_TIMEOUT_S):
            raise OSError(f"the fork server is not ready: {self.report}")
        try:
            self.process.stdin.write(json.dumps({"argv": list(argv), "env": dict(env), "cwd": str(cwd)}) + "\n")
            self.process.stdin.flush()
        except (OSError, ValueError) as exc:
            raise OSError(f"the fork server is gone: {exc}") from exc
        reply = self._reply(READY_TIMEOUT_S)
        if reply is None:             # it may still fork: no other kernel on this connection file, no more forks
            self.report = {"error": "no reply to a fork"}
            raise TimeoutError(f"the fork server did not answer in {READY_TIMEOUT_S:g} s")
        if "pid" not in reply:
            raise OSError(f"the fork server could not fork: {reply.get('error')}")
        return int(reply["pid"])

    def close(self) -> None:
        """Close the server's pipe (it kills its kernels and exits); kill it after 1 s; never raises."""
        with contextlib.suppress(Exception):
            self.process.stdin.close()
        with contextlib.suppress(Exception):
            self.process.wait(timeout=1.0)
        with contextlib.suppress(Exception):
            if self.process.poll() is None:
                self.process.kill()
                self.process.wait(timeout=1.0)
        with contextlib.suppress(Exception):
            self.process.stdout.close()


def _stat(pid: int):
    """``(state, start time)`` of process ``pid`` from ``/proc/<pid>/stat``, or None when it is gone."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as stat:
            fields = stat.read().rsplit(b")", 1)[1].split()
    except OSError:
        return None
    return fields[0], fields[19]


class _ForkedProcess:
    """What :class:`jupyter_client.provisioning.LocalProvisioner` asks of a ``Popen``, for a forked kernel
    (a child of the server, not of this process: no exit status, only whether it lives). It lives while its
    PID is a process started when the kernel was (not a reused PID) and not a zombie (a kernel the server
    has not collected yet, or one left to an init that collects no orphans)."""

    stdin = stdout = stderr = None

    def __init__(self, pid: int):
        self.pid, self.returncode = pid, None
        stat = _stat(pid)
        self.started = stat[1] if stat else None

    def poll(self):
        if self.returncode is None:
            stat = _stat(self.pid)
            if stat is None or stat[0] in (b"Z", b"X") or stat[1] != self.started:
                self.returncode = 0
        return self.returncode

    def same(self) -> bool:
        """Whether the PID is still the kernel's (alive, or a zombie the server has not collected: its PID and
        process group are not anyone else's yet)."""
        stat = _stat(self.pid)
        return stat is not None and stat[1] == self.started



    def wait(self, timeout=None):
        deadline = None if timeout is None else time.monotonic() + timeout
        while self.poll() is None:
            if deadline is not None and time.monotonic() > deadline:
                raise subprocess.TimeoutExpired(f"kernel {self.pid}", timeout)
            time.sleep(0.01)
        return self.returncode

    def send_signal(self, signum: int) -> None:
        if self.same():
            with contextlib.suppress(ProcessLookupError):
                os.kill(self.pid, signum)

    def kill(self) -> None:
        self.send_signal(signal.SIGKILL)

    def terminate(self) -> None:
        self.send_signal(signal.SIGTERM)


class ForkedProvisioner(LocalProvisioner):
    """jupyter_client's local provisioner, the kernel forked by a :class:`ForkServer` (launched the usual way
    when the server cannot fork).

    Parameters
    ----------
    server : ForkServer
        The server to fork from.
    **kwargs
        :class:`jupyter_client.provisioning.LocalProvisioner`'s (``kernel_id``, ``kernel_spec``, ``parent``).
    """

    def __init__(self, server: ForkServer, **kwargs):
        super().__init__(**kwargs)
        self.server, self.forked = server, False

    async def launch_kernel(self, cmd: list, **kwargs):
        """Fork the kernel ``cmd`` (``python -m ipykernel_launcher -f <file>``) from the server.

        Parameters
        ----------
        cmd : list of str
            The kernel's command line.
        **kwargs
            jupyter_client's launch options; ``env`` and ``cwd`` are the forked kernel's.
        """
        try:
            if list(cmd[self.server.skip - 2:self.server.skip]) != ["-m", "ipykernel_launcher"]:
                raise OSError(f"not an ipykernel command: {cmd}")
            env = dict(kwargs.get("env") or os.environ)
            if not kwargs.get("independent"):
                env["JPY_PARENT_PID"] = str(os.getpid())       # as jupyter_client's launcher sets it
            pid = self.server.fork(cmd[self.server.skip:], env, kwargs.get("cwd") or os.getcwd())
        except TimeoutError:
            raise
        except OSError:
            return await super().launch_kernel(cmd, **kwargs)
        self.process, self.pid, self.pgid, self.forked = _ForkedProcess(pid), pid, pid, True
        self.cwd = kwargs.get("cwd") or os.getcwd()
        return self.connection_info

    async def send_signal(self, signum: int) -> None:
        """Signal the kernel's process group, unless the kernel's PID may be another process's by now.

        Parameters
        ----------
        signum : int
            The signal.
        """
        if self.forked and self.process is not None and not self.process.same():
            return
        await super().send_signal(signum)


#: What ipykernel's shell puts in a kernel's environment before any import of the notebook's
#: (``ZMQInteractiveShell.init_environment``): the server's imports see it too.
_SHELL_ENV = {"TERM": "xterm-color", "CLICOLOR": "1", "FORCE_COLOR": "1", "CLICOLOR_FORCE": "1", "PAGER": "cat",
              "GIT_PAGER": "cat"}


def _python_of(spec) -> list | None:
    """The kernel spec's command line before ``-m ipykernel_launcher``, or None where it cannot be forked."""
    argv = list(spec.argv)
    at = next((i for i in range(1, len(argv) - 1) if argv[i:i + 2] == ["-m", "ipykernel_launcher"]), None)
    if at is None or not hasattr(os, "fork") or not sys.platform.startswith("linux"):
        return None
    if os.environ.get("BITLAB_SWEEP_FORK", "1").strip() == "0":
        return None
    return argv[:at]


def fork_server(kernel_name: str, cwd: str, prewarm: str, folder: str) -> ForkServer | None:
    """A :class:`ForkServer` for the kernel spec ``kernel_name`` (its imports start at once, in the background),
    or None where kernels cannot be forked (not Linux, another kind of kernel spec, ``BITLAB_SWEEP_FORK=0``).

    Parameters
    ----------
    kernel_name : str
        The kernel spec.
    cwd : str
        The server's working folder.
    prewarm : str
        :func:`bitlab.runs.warm_kernels.prewarm_code` of the notebook's imports.
    folder : str
        The sweep's kernel folder.
    """
    from jupyter_client.kernelspec import KernelSpecManager

    spec = KernelSpecManager().get_kernel_spec(kernel_name)
    python = _python_of(spec)
    if python is None:
        return None
    env = dict(os.environ, **(spec.env or {}), JPY_PARENT_PID=str(os.getpid()))
    if not env.get("MPLBACKEND"):
        env["MPLBACKEND"] = "module://matplotlib_inline.backend_inline"             # as ipykernel sets it
    env.update(_SHELL_ENV)
    return ForkServer(python, env, cwd, prewarm, folder)


def forked_manager(km, server: ForkServer) -> None:
    """Give the kernel manager ``km`` (not started) a :class:`ForkedProvisioner` of ``server``.

    Parameters
    ----------
    km : jupyter_client.manager.KernelManager
        The manager, before ``start_kernel``.
    server : ForkServer
        The server its kernel is forked from.
    """
    km.kernel_id = km.kernel_id or str(uuid.uuid4())
    km.provisioner = ForkedProvisioner(server, kernel_id=km.kernel_id, kernel_spec=km.kernel_spec, parent=km)
