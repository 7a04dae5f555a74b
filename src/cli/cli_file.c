/* cli_file.c -- the command's own output files: atomic text files (CSV) and PNG plots drawn by
 * /usr/bin/python3 with scripts/plot_sigma.py, and the mission report (scripts/mission_report.py).
 *
 * The atomic files follow DESIGN section 3 ("Output files are written to a temporary name and
 * renamed on success") with the rules of the library's writers (docs/io.md section 4
 * [io-atomic]): the temporary file lives next to the destination (same file system, so
 * rename(2) replaces the destination in one step), gets the permission bits of the file it
 * replaces (or 0666 minus the umask), is flushed and fsync'ed, then renamed; any failure
 * removes it, so nothing is left behind and an existing file is untouched; a symbolic link is
 * followed (its target is replaced, the link stays). The library's helper (src/io/atomic.c) is
 * private to it: the command uses the public headers only. */
#define _XOPEN_SOURCE 700

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"

extern char **environ;

/* Algorithmic constants */
#define PYTHON "/usr/bin/python3" /* the plotting interpreter: Debian's, where python3-matplotlib installs */
enum { PLOT_NO_MATPLOTLIB = 3 };  /* exit status of the scripts when matplotlib cannot be imported */

static char *dup_str(const char *s);
static int afile_fail(const char *verb, cli_afile *af, const char *what, int err);
static const char *find_script(const char *name, const char *env, char *buf, size_t n);
static int run_python(const char *verb, const char *what, const char *kind, const char *env, char **argv);

/* ---- helpers ------------------------------------------------------------- */

static char *dup_str(const char *s) {
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d) memcpy(d, s, n);
  return d;
}

/* "titop <verb>: <destination>: <what>[: <strerror>]; nothing written", then abort. */
static int afile_fail(const char *verb, cli_afile *af, const char *what, int err) {
  fprintf(stderr, "titop %s: %s: %s%s%s; nothing written\n", verb, af->final ? af->final : "?", what, err ? ": " : "",
          err ? strerror(err) : "");
  cli_afile_abort(af);
  return CLI_BAD_INPUT;
}

/* A helper script: $<env> when set; else the installed copy next to the executable
 * (<bindir>/TITOP_SCRIPT_DIR_REL/<name>); else the source tree's (TITOP_SCRIPT_DIR_SRC, CMake). */
static const char *find_script(const char *name, const char *env, char *buf, size_t n) {
  const char *e = getenv(env);
  if (e && e[0]) return e;
  ssize_t k = readlink("/proc/self/exe", buf, n - 1);
  if (k > 0 && (size_t)k < n - 1) {
    buf[k] = '\0';
    char *slash = strrchr(buf, '/');
    if (slash && (size_t)(slash - buf) + 3 + strlen(TITOP_SCRIPT_DIR_REL) + strlen(name) < n) {
      sprintf(slash + 1, "%s/%s", TITOP_SCRIPT_DIR_REL, name);
      if (access(buf, R_OK) == 0) return buf;
    }
  }
  snprintf(buf, n, "%s/%s", TITOP_SCRIPT_DIR_SRC, name);
  return buf;
}

/* ---- atomic files -------------------------------------------------------- */

int cli_afile_open(const char *verb, const char *path, int stream, cli_afile *af) {
  memset(af, 0, sizeof *af);
  mode_t um = umask(0);
  umask(um);
  af->mode = 0666 & ~(unsigned)um;
  if (!path || !path[0]) {
    fprintf(stderr, "titop %s: empty output path\n", verb);
    return CLI_BAD_INPUT;
  }
  struct stat sb;
  char *real = NULL;
  if (lstat(path, &sb) == 0 && S_ISLNK(sb.st_mode)) real = realpath(path, NULL); /* NULL: dangling */
  af->final = real ? real : dup_str(path);
  if (!af->final) return afile_fail(verb, af, "out of memory", 0);
  if (stat(af->final, &sb) == 0) {
    if (S_ISDIR(sb.st_mode)) return afile_fail(verb, af, "is a directory", 0);
    if (access(af->final, W_OK) != 0) return afile_fail(verb, af, "cannot be replaced", errno);
    af->mode = (unsigned)sb.st_mode & 07777;
  }
  const char *slash = strrchr(af->final, '/');
  const char *base = slash ? slash + 1 : af->final;
  size_t ndir = slash ? (size_t)(slash - af->final) + 1 : 0; /* the directory with its '/' */
  char *tmp = malloc(ndir + strlen(base) + 9);
  if (!tmp) return afile_fail(verb, af, "out of memory", 0);
  memcpy(tmp, af->final, ndir);
  sprintf(tmp + ndir, ".%s.XXXXXX", base);
  int fd = mkstemp(tmp);
  if (fd < 0) {
    int e = errno;
    free(tmp);
    return afile_fail(verb, af, "cannot create a temporary file in its directory", e);
  }
  af->tmp = tmp;
  if (!stream) {
    close(fd); /* a name for another program to write */
    return CLI_OK;
  }
  af->fp = fdopen(fd, "w");
  if (!af->fp) {
    int e = errno;
    close(fd);
    return afile_fail(verb, af, "cannot open the temporary file", e);
  }
  return CLI_OK;
}

int cli_afile_commit(const char *verb, cli_afile *af) {
  if (af->fp) {
    int bad = ferror(af->fp) || fflush(af->fp) != 0, e = errno;
    if (!bad && fsync(fileno(af->fp)) != 0) bad = 1, e = errno;
    if (fclose(af->fp) != 0 && !bad) bad = 1, e = errno;
    af->fp = NULL;
    if (bad) return afile_fail(verb, af, "write failed", e);
  } else {
    /* written by another program: it must exist and be non-empty */
    int fd = open(af->tmp, O_RDONLY);
    if (fd < 0) return afile_fail(verb, af, "the temporary file disappeared", errno);
    struct stat sb;
    int bad = fstat(fd, &sb) != 0 || sb.st_size == 0 || fsync(fd) != 0;
    close(fd);
    if (bad) return afile_fail(verb, af, "the file was not written", 0);
  }
  if (chmod(af->tmp, (mode_t)af->mode) != 0) return afile_fail(verb, af, "cannot set the permissions", errno);
  if (rename(af->tmp, af->final) != 0) return afile_fail(verb, af, "cannot rename the temporary file", errno);
  free(af->tmp);
  free(af->final);
  memset(af, 0, sizeof *af);
  return CLI_OK;
}

void cli_afile_abort(cli_afile *af) {
  if (af->fp) fclose(af->fp);
  if (af->tmp) unlink(af->tmp);
  free(af->tmp);
  free(af->final);
  memset(af, 0, sizeof *af);
}

/* ---- plots (scripts/plot_sigma.py) ---------------------------------------- */

/* Run /usr/bin/python3 with argv (argv[1] the script); what: the option or step for messages;
 * kind and env: the script's role and the variable that overrides it (messages). */
static int run_python(const char *verb, const char *what, const char *kind, const char *env, char **argv) {
  const char *script = argv[1];
  if (access(script, R_OK) != 0) {
    fprintf(stderr, "titop %s: %s: the %s script %s is missing (set %s)\n", verb, what, kind, script, env);
    return CLI_BAD_INPUT;
  }
  fflush(stdout);
  fflush(stderr);
  pid_t pid;
  int err = posix_spawn(&pid, PYTHON, NULL, NULL, argv, environ);
  if (err != 0) {
    fprintf(stderr, "titop %s: %s: cannot run %s: %s (python3-matplotlib draws the plots)\n", verb, what, PYTHON,
            strerror(err));
    return CLI_BAD_INPUT;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) {
      fprintf(stderr, "titop %s: %s: waiting for %s: %s\n", verb, what, PYTHON, strerror(errno));
      return CLI_BAD_INPUT;
    }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return CLI_OK;
  if (WIFEXITED(status) && WEXITSTATUS(status) == PLOT_NO_MATPLOTLIB)
    fprintf(stderr, "titop %s: %s: matplotlib is not available to %s (Debian: apt-get install python3-matplotlib)\n",
            verb, what, PYTHON);
  else if (WIFEXITED(status))
    fprintf(stderr, "titop %s: %s: %s failed (exit %d)\n", verb, what, script, WEXITSTATUS(status));
  else
    fprintf(stderr, "titop %s: %s: %s was killed by signal %d\n", verb, what, PYTHON,
            WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return CLI_BAD_INPUT;
}

int cli_plot(const char *verb, const char *csv, const char *png, const char *title, const char *ylabel, int xlog,
             int db) {
  char buf[PATH_MAX];
  const char *script = find_script("plot_sigma.py", "TITOP_PLOT_SCRIPT", buf, sizeof buf);
  char *argv[] = {(char *)PYTHON, (char *)script,     (char *)csv,           (char *)png,
                  "--title",      (char *)title,      "--ylabel",            (char *)ylabel,
                  xlog ? "--xlog" : "--xlin",         db ? "--db" : "--lin", NULL};
  return run_python(verb, "--png", "plotting", "TITOP_PLOT_SCRIPT", argv);
}

int cli_script(const char *verb, const char *name, const char *env, const char *dir) {
  char buf[PATH_MAX];
  const char *script = find_script(name, env, buf, sizeof buf);
  char *argv[] = {(char *)PYTHON, (char *)script, (char *)dir, NULL};
  return run_python(verb, "report", "report", env, argv);
}

int cli_report(const char *verb, const char *dir) {
  return cli_script(verb, "mission_report.py", "TITOP_REPORT_SCRIPT", dir);
}
