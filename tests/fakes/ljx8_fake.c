/*
 * A fake of Keyence's LJ-X8000 Communication Library (LJX8_IF) for the binding's tests.
 *
 * It exports the functions app/cell/ljx.py calls, with the struct layouts
 * app/cell/ljx_library.py declares, and behaves like a controller with an LJ-X8200 head
 * (full Z range 68 mm) without any network:
 *
 *   FAKE_LJX_ENDPOINTS   "ip:port[,ip:port...]": the only endpoints LJX8IF_EthernetOpen
 *                        accepts; any other returns LJX8IF_RC_ERR_OPEN (0x1000).
 *   FAKE_LJX_POINTS      points per profile (default 3200, at most 3200).
 *   FAKE_LJX_X_START     X of the first point, 0.01 um (default -4000000).
 *   FAKE_LJX_X_PITCH     X pitch, 0.01 um (default 2500).
 *   FAKE_LJX_LUMINANCE   "1": luminance words follow the heights.
 *   FAKE_LJX_FAIL        "Function:code[@n][,...]": that function (name without LJX8IF_)
 *                        returns `code` on every call after its first n (default 0).
 *   FAKE_LJX_CONTROLLER_ERRORS  "code[,code...]": what LJX8IF_GetError reports.
 *   FAKE_LJX_HS_INTERRUPT_AFTER k: after k callback batches the high-speed thread sends one
 *                        notification 0x1 (communication interrupted) and stops.
 *   FAKE_LJX_SCENE       "host:port": take every profile's heights from a scene server
 *                        (tests/fakes/ljx_scene.py) instead of the formula below.
 *
 * Synthetic profile, row i (trigger order since measurement start), column j of P, with the
 * configured Z window centre zc and range R (0.01 um):
 *   h = zc + (j - P/2)                    a plane tilted by 0.01 um per column
 *       + R/8       if j >= P/2           a step
 *       - R/4       if P/8 <= j < P/4 and (i / 16) odd      a hole, every other 16 rows
 *   column 3 + (i % 4) holds special value 0x80000000 + (i % 4): alarm, invalid, dead zone,
 *   not processed in turn; luminance = (i + j) % 1024.
 * Trigger count of row i is i + 1; encoder count is 1000 + 4 i, or the scene's (per
 * acquisition: a batch or a high-speed session).
 *
 * Timing, CLOCK_MONOTONIC (the clock of Python's time.monotonic) at the sampling frequency f:
 * a batch's row i is triggered at StartMeasure + (i + 1) / f and readable from then on. A
 * high-speed session with K profiles per callback triggers row i at S + K / f + i / f (S: the
 * start of its thread) and calls back with rows nK..nK+K-1 at the instant of the last one's
 * trigger (later, once a scene has answered for them); the host dates rows by their trigger
 * and encoder counts, not by when they arrive. StopHighSpeedDataCommunication still sends every
 * group whose last profile was triggered before it was called (late, if a slow scene held it
 * up), as a controller sends what it measured, and then stops.
 *
 * Scene protocol (FAKE_LJX_SCENE): one TCP connection per device, opened on first use, kept
 * across sessions, closed by CommunicationClose and Finalize (or a failure). Per group of K
 * profiles the fake sends, in the host's (little-endian) byte order, unpadded:
 *   "LJXS", uint32 K, uint32 P, int32 X start, int32 X pitch, int32 Z centre, int32 Z range,
 *   K float64 trigger times (CLOCK_MONOTONIC s)
 * (X and Z in 0.01 um: the profile info's X, the Z window held now, the range as a length),
 * and reads back K int32 encoder counts (what the encoder input had counted at each trigger:
 * the profile header's lEncoderCount) followed by K * P int32 height words, profile-major:
 * heights in 0.01 um of device Z, or the special values 0x80000000..0x80000003 the formula
 * uses. Luminance stays the formula's.
 * The high-speed thread asks for each group once its last trigger instant has passed (a
 * controller measures the present, never the future: a scene answering from a motion model
 * must not be asked about an instant before the motion that reaches it is known) and
 * delivers the group when the answer arrives, so a slow scene delays delivery only. An
 * unreachable,
 * closed, malformed or silent (SCENE_TIMEOUT_MS) scene is a lost link: the high-speed thread
 * sends notification 0x1 and stops; GetBatchProfile returns 0x1003 (receive failed).
 *
 * Fake-only introspection: FakeLjx_Count(name) is how often that function was called.
 */
#include <errno.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

typedef uint8_t BYTE;
typedef uint16_t WORD;
typedef uint32_t DWORD;
typedef int32_t LONG;

#define RC_OK 0x0000
#define RC_ERR_OPEN 0x1000
#define RC_ERR_NOT_OPEN 0x1001
#define RC_ERR_RECEIVE 0x1003
#define RC_ERR_PARAMETER 0x1006
#define RC_ERR_HISPEED_NO_DEVICE 0x1009
#define RC_ERR_HISPEED_OPEN_YET 0x100A
#define RC_ERR_BUFFER_SHORT 0x100C

#define MAX_DEVICES 6
#define MAX_POINTS 3200
#define FULL_RANGE 6800000 /* 68 mm in 0.01 um */
#define SCENE_TIMEOUT_MS 2000
#define SCENE_HEADER 28

/* setting addresses, mirrored from app/cell/ljx_library.py */
#define TYPE_PROGRAM0 0x10
#define CAT_TRIGGER 0x00
#define ITEM_SAMPLING 0x02
#define ITEM_BATCH 0x03
#define ITEM_BATCH_POINTS 0x0A
#define CAT_PROFILE 0x02
#define ITEM_Z_RANGE 0x06
#define ITEM_Z_CENTER 0x07

static const double SAMPLING_HZ[] = {10, 20, 50, 100, 200, 500, 1000, 2000, 4000, 8000, 16000};
#define N_SAMPLING (sizeof SAMPLING_HZ / sizeof SAMPLING_HZ[0])

typedef struct { BYTE abyIpAddress[4]; WORD wPortNo; BYTE reserve[2]; } LJX8IF_ETHERNET_CONFIG;
typedef struct {
    BYTE byType, byCategory, byItem, reserve, byTarget1, byTarget2, byTarget3, byTarget4;
} LJX8IF_TARGET_SETTING;
typedef struct {
    BYTE byProfileCount, reserve1, byLuminanceOutput, reserve2;
    WORD wProfileDataCount; BYTE reserve3[2]; LONG lXStart; LONG lXPitch;
} LJX8IF_PROFILE_INFO;
typedef struct { DWORD reserve; DWORD dwTriggerCount; LONG lEncoderCount; DWORD reserve2[3]; }
    LJX8IF_PROFILE_HEADER;
typedef struct {
    BYTE byTargetBank, byPositionMode, reserve[2];
    DWORD dwGetBatchNo, dwGetProfileNo; BYTE byGetProfileCount, byErase, reserve2[2];
} LJX8IF_GET_BATCH_PROFILE_REQUEST;
typedef struct {
    DWORD dwCurrentBatchNo, dwCurrentBatchProfileCount, dwOldestBatchNo,
        dwOldestBatchProfileCount, dwGetBatchNo, dwGetBatchProfileCount, dwGetBatchTopProfileNo;
    BYTE byGetProfileCount, byCurrentBatchCommited, reserve[2];
} LJX8IF_GET_BATCH_PROFILE_RESPONSE;
typedef struct { BYTE bySendPosition, reserve[3]; } LJX8IF_HIGH_SPEED_PRE_START_REQ;
typedef struct { int nMajorNumber, nMinorNumber, nRevisionNumber, nBuildNumber; }
    LJX8IF_VERSION_INFO;
typedef void (*LJX8IF_CALLBACK)(BYTE *pBuffer, DWORD dwSize, DWORD dwCount, DWORD dwNotify,
                                DWORD dwUser);

typedef struct { BYTE key[7]; BYTE value[4]; int used; } Setting;

typedef struct {
    int open;
    Setting settings[32];
    DWORD batch_no;
    int measuring;
    struct timespec batch_start;
    DWORD stopped_count; /* profiles when StopMeasure ended the batch early, else 0 */
    int stopped;
    /* high-speed */
    int hs_initialized, hs_prestarted, hs_running;
    LJX8IF_CALLBACK callback;
    DWORD hs_count, hs_user;
    pthread_t hs_thread;
    volatile int hs_stop;
    volatile double hs_stop_at; /* CLOCK_MONOTONIC s of the stop request */
    /* scene server link: held from a request until its answer */
    pthread_mutex_t scene_lock;
    int scene_fd; /* -1: not connected */
    char scene_endpoint[64];
} Device;

static Device devices[MAX_DEVICES];
static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
static int initialized;

/* ---- call counting and error injection ---- */

#define N_FUNCS 32
static struct { char name[48]; long count; } calls[N_FUNCS];

static long count_call(const char *fn) {
    pthread_mutex_lock(&lock);
    long c = 0;
    for (int k = 0; k < N_FUNCS; k++) {
        if (calls[k].name[0] == 0) {
            snprintf(calls[k].name, sizeof calls[k].name, "%s", fn);
        }
        if (strcmp(calls[k].name, fn) == 0) {
            c = ++calls[k].count;
            break;
        }
    }
    pthread_mutex_unlock(&lock);
    return c;
}

long FakeLjx_Count(const char *fn) {
    long c = 0;
    pthread_mutex_lock(&lock);
    for (int k = 0; k < N_FUNCS; k++)
        if (strcmp(calls[k].name, fn) == 0) c = calls[k].count;
    pthread_mutex_unlock(&lock);
    return c;
}

/* the injected return code of this call of fn, or RC_OK */
static LONG injected(const char *fn) {
    long nth = count_call(fn);
    const char *spec = getenv("FAKE_LJX_FAIL");
    if (!spec) return RC_OK;
    size_t n = strlen(fn);
    for (const char *p = spec; *p;) {
        if (strncmp(p, fn, n) == 0 && p[n] == ':') {
            char *end;
            long code = strtol(p + n + 1, &end, 0);
            long after = 0;
            if (*end == '@') after = strtol(end + 1, &end, 0);
            if (nth > after) return (LONG)code;
        }
        const char *comma = strchr(p, ',');
        if (!comma) break;
        p = comma + 1;
    }
    return RC_OK;
}

#define ENTER(fn)                     \
    do {                              \
        LONG rc_ = injected(fn);      \
        if (rc_ != RC_OK) return rc_; \
    } while (0)

static long env_long(const char *name, long fallback) {
    const char *v = getenv(name);
    return v && *v ? strtol(v, NULL, 0) : fallback;
}

static Device *device(LONG id) {
    if (!initialized || id < 0 || id >= MAX_DEVICES || !devices[id].open) return NULL;
    return &devices[id];
}

/* ---- settings ---- */

static void setting_key(LJX8IF_TARGET_SETTING t, BYTE key[7]) {
    BYTE k[7] = {t.byType, t.byCategory, t.byItem, t.byTarget1, t.byTarget2, t.byTarget3,
                 t.byTarget4};
    memcpy(key, k, 7);
}

static Setting *find_setting(Device *d, const BYTE key[7], int create) {
    for (int k = 0; k < 32; k++)
        if (d->settings[k].used && memcmp(d->settings[k].key, key, 7) == 0)
            return &d->settings[k];
    if (!create) return NULL;
    for (int k = 0; k < 32; k++)
        if (!d->settings[k].used) {
            d->settings[k].used = 1;
            memcpy(d->settings[k].key, key, 7);
            memset(d->settings[k].value, 0, 4);
            return &d->settings[k];
        }
    return NULL;
}

static int32_t setting_value(Device *d, BYTE category, BYTE item, int32_t fallback) {
    BYTE key[7] = {TYPE_PROGRAM0, category, item, 0, 0, 0, 0};
    Setting *s = find_setting(d, key, 0);
    if (!s) return fallback;
    int32_t v;
    memcpy(&v, s->value, 4);
    return v;
}

static double sampling_hz(Device *d) {
    int32_t code = setting_value(d, CAT_TRIGGER, ITEM_SAMPLING, 6);
    return code >= 0 && (size_t)code < N_SAMPLING ? SAMPLING_HZ[code] : 1000.0;
}

/* ---- synthetic profiles ---- */

static DWORD points(void) {
    long p = env_long("FAKE_LJX_POINTS", MAX_POINTS);
    return p < 1 ? 1 : p > MAX_POINTS ? MAX_POINTS : (DWORD)p;
}

static int luminance(void) { return env_long("FAKE_LJX_LUMINANCE", 0) == 1; }

static size_t profile_bytes(void) {
    return sizeof(LJX8IF_PROFILE_HEADER) + 4u * points() * (luminance() ? 2 : 1) + 4u;
}

static void fill_info(LJX8IF_PROFILE_INFO *info) {
    memset(info, 0, sizeof *info);
    info->byProfileCount = 1;
    info->byLuminanceOutput = (BYTE)luminance();
    info->wProfileDataCount = (WORD)points();
    info->lXStart = (LONG)env_long("FAKE_LJX_X_START", -4000000);
    info->lXPitch = (LONG)env_long("FAKE_LJX_X_PITCH", 2500);
}

/* the Z window held now, 0.01 um: centre and range as a length */
static void z_window(Device *d, int32_t *center, int32_t *range) {
    int32_t code = setting_value(d, CAT_PROFILE, ITEM_Z_RANGE, 0);
    *range = FULL_RANGE >> (code < 0 || code > 4 ? 0 : code);
    *center = setting_value(d, CAT_PROFILE, ITEM_Z_CENTER, 0);
}

/* profile of row i: `heights` (P words from the scene) and `encoder` (its encoder count, from
   the scene) or, if NULL, the formula's */
static void write_profile(Device *d, DWORD i, const int32_t *heights, const int32_t *encoder,
                          BYTE *out) {
    DWORD p = points();
    int lum = luminance();
    int32_t range, zc;
    z_window(d, &zc, &range);
    LJX8IF_PROFILE_HEADER h = {0, i + 1,
                               encoder ? (LONG)*encoder : (LONG)(1000 + 4 * (int64_t)i),
                               {0, 0, 0}};
    memcpy(out, &h, sizeof h);
    int32_t *words = (int32_t *)(out + sizeof h);
    for (DWORD j = 0; j < p; j++) {
        int32_t v = zc + ((int32_t)j - (int32_t)(p / 2));
        if (j >= p / 2) v += range / 8;
        if (j >= p / 8 && j < p / 4 && (i / 16) % 2 == 1) v -= range / 4;
        if (j == 3 + i % 4) v = (int32_t)(0x80000000u + i % 4);
        words[j] = heights ? heights[j] : v;
        if (lum) words[p + j] = (int32_t)((i + j) % 1024);
    }
    memset(out + sizeof h + 4u * p * (lum ? 2 : 1), 0, 4);
}

/* ---- scene server ---- */

static double now_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + t.tv_nsec * 1e-9;
}

static void sleep_until(double t) {
    struct timespec at = {(time_t)t, 0};
    at.tv_nsec = (long)((t - (double)at.tv_sec) * 1e9);
    if (at.tv_nsec > 999999999L) at.tv_nsec = 999999999L;
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, NULL) == EINTR) {
    }
}

/* FAKE_LJX_SCENE, or NULL when unset or empty */
static const char *scene_endpoint(void) {
    const char *e = getenv("FAKE_LJX_SCENE");
    return e && *e ? e : NULL;
}

static void scene_close(Device *d) {
    if (d->scene_fd >= 0) close(d->scene_fd);
    d->scene_fd = -1;
}

/* connect to `endpoint` unless already connected there; 0, or -1 */
static int scene_connect(Device *d, const char *endpoint) {
    if (d->scene_fd >= 0 && strcmp(d->scene_endpoint, endpoint) == 0) return 0;
    scene_close(d);
    char host[64];
    const char *colon = strrchr(endpoint, ':');
    if (!colon || colon == endpoint || (size_t)(colon - endpoint) >= sizeof host) return -1;
    memcpy(host, endpoint, (size_t)(colon - endpoint));
    host[colon - endpoint] = 0;
    struct addrinfo hints, *found;
    memset(&hints, 0, sizeof hints);
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_STREAM;
    if (getaddrinfo(host, colon + 1, &hints, &found) != 0) return -1;
    int fd = socket(found->ai_family, found->ai_socktype | SOCK_CLOEXEC, found->ai_protocol);
    int ok = fd >= 0 && connect(fd, found->ai_addr, found->ai_addrlen) == 0;
    freeaddrinfo(found);
    if (!ok) {
        if (fd >= 0) close(fd);
        return -1;
    }
    int one = 1; /* a request is one small write: do not let Nagle hold it back */
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    d->scene_fd = fd;
    snprintf(d->scene_endpoint, sizeof d->scene_endpoint, "%s", endpoint);
    return 0;
}

static int send_all(int fd, const BYTE *data, size_t n) {
    while (n > 0) {
        ssize_t k = send(fd, data, n, MSG_NOSIGNAL);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) return -1;
        data += k;
        n -= (size_t)k;
    }
    return 0;
}

static int recv_all(int fd, BYTE *data, size_t n) {
    double deadline = now_s() + SCENE_TIMEOUT_MS * 1e-3;
    while (n > 0) {
        int left_ms = (int)((deadline - now_s()) * 1e3);
        struct pollfd ready = {fd, POLLIN, 0};
        int r = left_ms > 0 ? poll(&ready, 1, left_ms) : 0;
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) return -1;
        ssize_t k = recv(fd, data, n, 0);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) return -1;
        data += k;
        n -= (size_t)k;
    }
    return 0;
}

/* Ask `endpoint` for the heights of k profiles triggered at `times`: 0 with the link locked
   until scene_answer, or -1 (link lost and closed, unlocked). */
static int scene_ask(Device *d, const char *endpoint, DWORD k, const double *times) {
    LJX8IF_PROFILE_INFO info;
    fill_info(&info);
    int32_t zc, range;
    z_window(d, &zc, &range);
    uint32_t counts[2] = {k, info.wProfileDataCount};
    int32_t geometry[4] = {info.lXStart, info.lXPitch, zc, range};
    size_t size = SCENE_HEADER + 8u * k;
    BYTE *request = malloc(size);
    pthread_mutex_lock(&d->scene_lock);
    int rc = request && scene_connect(d, endpoint) == 0 ? 0 : -1;
    if (rc == 0) {
        memcpy(request, "LJXS", 4);
        memcpy(request + 4, counts, sizeof counts);
        memcpy(request + 12, geometry, sizeof geometry);
        memcpy(request + SCENE_HEADER, times, 8u * k);
        rc = send_all(d->scene_fd, request, size);
    }
    free(request);
    if (rc != 0) {
        scene_close(d);
        pthread_mutex_unlock(&d->scene_lock);
    }
    return rc;
}

/* Read the answer to scene_ask, n words, and unlock the link: 0, or -1 (link lost, closed). */
static int scene_answer(Device *d, int32_t *words, size_t n) {
    int rc = recv_all(d->scene_fd, (BYTE *)words, 4 * n);
    if (rc != 0) scene_close(d);
    pthread_mutex_unlock(&d->scene_lock);
    return rc;
}

/* times[j] = first + (row + j) / f for j < k: the trigger instants of rows row.. */
static const double *trigger_times(double *times, DWORD row, DWORD k, double first, double f) {
    for (DWORD j = 0; j < k; j++) times[j] = first + (double)(row + j) / f;
    return times;
}

/* ---- library ---- */

static void seed(Device *d, BYTE category, BYTE item, int32_t value) {
    BYTE key[7] = {TYPE_PROGRAM0, category, item, 0, 0, 0, 0};
    memcpy(find_setting(d, key, 1)->value, &value, 4);
}

/* Settings live in the controller: they survive the host's Finalize and Initialize. */
LONG LJX8IF_Initialize(void) {
    ENTER("Initialize");
    static int seeded;
    pthread_mutex_lock(&lock);
    for (int k = 0; k < MAX_DEVICES; k++) {
        Device *d = &devices[k];
        if (!seeded) {
            memset(d, 0, sizeof *d);
            pthread_mutex_init(&d->scene_lock, NULL);
            d->scene_fd = -1;
            seed(d, CAT_TRIGGER, ITEM_SAMPLING, 6); /* 1 kHz */
            seed(d, CAT_TRIGGER, ITEM_BATCH, 0);
            seed(d, CAT_TRIGGER, ITEM_BATCH_POINTS, 100);
            seed(d, CAT_PROFILE, ITEM_Z_RANGE, 0);
            seed(d, CAT_PROFILE, ITEM_Z_CENTER, 0);
        }
        d->open = d->measuring = d->stopped = 0;
        d->hs_initialized = d->hs_prestarted = d->hs_running = 0;
    }
    seeded = 1;
    initialized = 1;
    pthread_mutex_unlock(&lock);
    return RC_OK;
}

static LONG stop_high_speed(Device *d);

LONG LJX8IF_Finalize(void) {
    ENTER("Finalize");
    for (int k = 0; k < MAX_DEVICES; k++) {
        if (devices[k].hs_running) stop_high_speed(&devices[k]);
        pthread_mutex_lock(&devices[k].scene_lock);
        scene_close(&devices[k]);
        pthread_mutex_unlock(&devices[k].scene_lock);
    }
    initialized = 0;
    return RC_OK;
}

LJX8IF_VERSION_INFO LJX8IF_GetVersion(void) {
    count_call("GetVersion");
    LJX8IF_VERSION_INFO v = {1, 7, 0, 42};
    return v;
}

LONG LJX8IF_EthernetOpen(LONG lDeviceId, LJX8IF_ETHERNET_CONFIG *cfg) {
    ENTER("EthernetOpen");
    if (!initialized || lDeviceId < 0 || lDeviceId >= MAX_DEVICES || !cfg)
        return RC_ERR_PARAMETER;
    char want[32];
    snprintf(want, sizeof want, "%u.%u.%u.%u:%u", cfg->abyIpAddress[0], cfg->abyIpAddress[1],
             cfg->abyIpAddress[2], cfg->abyIpAddress[3], cfg->wPortNo);
    const char *list = getenv("FAKE_LJX_ENDPOINTS");
    size_t n = strlen(want);
    for (const char *p = list ? list : ""; *p;) {
        if (strncmp(p, want, n) == 0 && (p[n] == ',' || p[n] == 0)) {
            Device *d = &devices[lDeviceId]; /* settings survive, as on a controller */
            if (d->hs_running) stop_high_speed(d);
            d->open = 1;
            d->measuring = d->stopped = 0;
            d->hs_initialized = d->hs_prestarted = 0;
            return RC_OK;
        }
        const char *comma = strchr(p, ',');
        if (!comma) break;
        p = comma + 1;
    }
    return RC_ERR_OPEN;
}

LONG LJX8IF_CommunicationClose(LONG lDeviceId) {
    ENTER("CommunicationClose");
    Device *d = device(lDeviceId);
    if (!d) return RC_ERR_NOT_OPEN;
    if (d->hs_running) stop_high_speed(d);
    pthread_mutex_lock(&d->scene_lock);
    scene_close(d);
    pthread_mutex_unlock(&d->scene_lock);
    d->open = 0;
    return RC_OK;
}

LONG LJX8IF_GetError(LONG lDeviceId, BYTE byReceivedMax, BYTE *pbyErrCount, WORD *pwErrCode) {
    ENTER("GetError");
    if (!device(lDeviceId)) return RC_ERR_NOT_OPEN;
    if (!pbyErrCount || !pwErrCode) return RC_ERR_PARAMETER;
    BYTE count = 0;
    const char *list = getenv("FAKE_LJX_CONTROLLER_ERRORS");
    for (const char *p = list ? list : ""; *p && count < byReceivedMax;) {
        char *end;
        pwErrCode[count++] = (WORD)strtol(p, &end, 0);
        if (*end != ',') break;
        p = end + 1;
    }
    *pbyErrCount = count;
    return RC_OK;
}

LONG LJX8IF_ClearMemory(LONG lDeviceId) {
    ENTER("ClearMemory");
    Device *d = device(lDeviceId);
    if (!d) return RC_ERR_NOT_OPEN;
    d->measuring = 0;
    d->stopped = 0;
    return RC_OK;
}

LONG LJX8IF_SetSetting(LONG lDeviceId, BYTE byDepth, LJX8IF_TARGET_SETTING TargetSetting,
                       void *pData, DWORD dwDataSize, DWORD *pdwError) {
    ENTER("SetSetting");
    Device *d = device(lDeviceId);
    if (!d) return RC_ERR_NOT_OPEN;
    if (byDepth > 2 || !pData || dwDataSize != 4 || !pdwError) return RC_ERR_PARAMETER;
    BYTE key[7];
    setting_key(TargetSetting, key);
    Setting *s = find_setting(d, key, 1);
    if (!s) return RC_ERR_PARAMETER;
    memcpy(s->value, pData, 4);
    *pdwError = 0;
    return RC_OK;
}

LONG LJX8IF_GetSetting(LONG lDeviceId, BYTE byDepth, LJX8IF_TARGET_SETTING TargetSetting,
                       void *pData, DWORD dwDataSize) {
    ENTER("GetSetting");
    Device *d = device(lDeviceId);
    if (!d) return RC_ERR_NOT_OPEN;
    if (byDepth > 2 || !pData || dwDataSize != 4) return RC_ERR_PARAMETER;
    BYTE key[7];
    setting_key(TargetSetting, key);
    Setting *s = find_setting(d, key, 0);
    if (s) memcpy(pData, s->value, 4);
    else memset(pData, 0, 4);
    return RC_OK;
}

LONG LJX8IF_StartMeasure(LONG lDeviceId) {
    ENTER("StartMeasure");
    Device *d = device(lDeviceId);
    if (!d) return RC_ERR_NOT_OPEN;
    d->batch_no++;
    d->measuring = 1;
    d->stopped = 0;
    clock_gettime(CLOCK_MONOTONIC, &d->batch_start);
    return RC_OK;
}

/* profiles of the current batch so far, and whether it is complete */
static DWORD batch_available(Device *d, int *committed) {
    DWORD target = (DWORD)setting_value(d, CAT_TRIGGER, ITEM_BATCH_POINTS, 100);
    if (d->stopped) {
        *committed = 1;
        return d->stopped_count;
    }
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    double elapsed = (now.tv_sec - d->batch_start.tv_sec) +
                     (now.tv_nsec - d->batch_start.tv_nsec) * 1e-9;
    double n = elapsed * sampling_hz(d);
    DWORD have = n >= target ? target : (DWORD)n;
    *committed = have == target;
    return have;
}

LONG LJX8IF_StopMeasure(LONG lDeviceId) {
    ENTER("StopMeasure");
    Device *d = device(lDeviceId);
    if (!d) return RC_ERR_NOT_OPEN;
    if (d->measuring && !d->stopped) {
        int committed;
        d->stopped_count = batch_available(d, &committed);
        d->stopped = 1;
    }
    return RC_OK;
}

LONG LJX8IF_GetBatchProfile(LONG lDeviceId, LJX8IF_GET_BATCH_PROFILE_REQUEST *pReq,
                            LJX8IF_GET_BATCH_PROFILE_RESPONSE *pRsp,
                            LJX8IF_PROFILE_INFO *pProfileInfo, DWORD *pdwBatchData,
                            DWORD dwDataSize) {
    ENTER("GetBatchProfile");
    Device *d = device(lDeviceId);
    if (!d) return RC_ERR_NOT_OPEN;
    if (!pReq || !pRsp || !pProfileInfo || !pdwBatchData) return RC_ERR_PARAMETER;
    if (setting_value(d, CAT_TRIGGER, ITEM_BATCH, 0) != 1 || !d->measuring)
        return RC_ERR_PARAMETER;
    /* position modes: 0x00 current batch, 0x02 the batch numbered in the request */
    if (pReq->byPositionMode == 0x02 && pReq->dwGetBatchNo != d->batch_no) return RC_ERR_PARAMETER;
    if (pReq->byPositionMode != 0x00 && pReq->byPositionMode != 0x02) return RC_ERR_PARAMETER;
    int committed;
    DWORD have = batch_available(d, &committed);
    if (pReq->dwGetProfileNo > have) return RC_ERR_PARAMETER;
    DWORD count = have - pReq->dwGetProfileNo;
    if (count > pReq->byGetProfileCount) count = pReq->byGetProfileCount;
    if ((size_t)count * profile_bytes() > dwDataSize) return RC_ERR_BUFFER_SHORT;
    memset(pRsp, 0, sizeof *pRsp);
    pRsp->dwCurrentBatchNo = pRsp->dwOldestBatchNo = pRsp->dwGetBatchNo = d->batch_no;
    pRsp->dwCurrentBatchProfileCount = pRsp->dwOldestBatchProfileCount =
        pRsp->dwGetBatchProfileCount = have;
    pRsp->dwGetBatchTopProfileNo = pReq->dwGetProfileNo;
    pRsp->byGetProfileCount = (BYTE)count;
    pRsp->byCurrentBatchCommited = (BYTE)committed;
    fill_info(pProfileInfo);
    DWORD p = points();
    const char *scene = scene_endpoint();
    int32_t *heights = scene && count ? malloc(4u * (p + 1) * count) : NULL;
    if (scene && count) {
        double *times = malloc(8u * count);
        double start = (double)d->batch_start.tv_sec + d->batch_start.tv_nsec * 1e-9;
        int lost = !heights || !times ||
                   scene_ask(d, scene, count,
                             trigger_times(times, pReq->dwGetProfileNo + 1, count, start,
                                           sampling_hz(d))) != 0 ||
                   scene_answer(d, heights, (size_t)(p + 1) * count) != 0;
        free(times);
        if (lost) {
            free(heights);
            return RC_ERR_RECEIVE;
        }
    }
    for (DWORD k = 0; k < count; k++)
        write_profile(d, pReq->dwGetProfileNo + k,
                      heights ? heights + count + (size_t)k * p : NULL,
                      heights ? heights + k : NULL, (BYTE *)pdwBatchData + k * profile_bytes());
    free(heights);
    return RC_OK;
}

/* ---- high-speed communication ---- */

/* The stream (timing in the header comment). With a scene, one request is always in flight
   and its answer is read even when stopping, so the link stays in step for the next session. */
static void *high_speed_thread(void *arg) {
    Device *d = arg;
    DWORD group = d->hs_count, p = points();
    size_t size = profile_bytes();
    double f = sampling_hz(d);
    double first = now_s() + group / f;
    long interrupt_after = env_long("FAKE_LJX_HS_INTERRUPT_AFTER", -1);
    const char *scene = scene_endpoint();
    BYTE *buffer = malloc(size * group);
    int32_t *heights = scene ? malloc(4u * (p + 1) * group) : NULL;
    double *times = scene ? malloc(8u * group) : NULL;
    int lost = !buffer || (scene && (!heights || !times));
    for (long sent = 0; !lost; sent++) {
        DWORD row = (DWORD)sent * group;
        double last = first + (double)(row + group - 1) / f;
        /* a group measured before the stop request is still sent, late if its rendering was */
        if (d->hs_stop && last > d->hs_stop_at) break;
        /* measured at its triggers: the scene is asked once they have passed, never ahead */
        sleep_until(last);
        if (d->hs_stop && last > d->hs_stop_at) break;
        if (scene) {
            lost = scene_ask(d, scene, group, trigger_times(times, row, group, first, f)) != 0;
            if (!lost) lost = scene_answer(d, heights, (size_t)(p + 1) * group) != 0;
            if (lost) break;
        }
        for (DWORD k = 0; k < group; k++)
            write_profile(d, row + k, heights ? heights + group + (size_t)k * p : NULL,
                          heights ? heights + k : NULL, buffer + k * size);
        if (sent == interrupt_after) {
            lost = 1;
            break;
        }
        d->callback(buffer, (DWORD)size, group, 0, d->hs_user);
    }
    if (lost) d->callback(buffer, (DWORD)size, 0, 0x1, d->hs_user);
    free(buffer);
    free(heights);
    free(times);
    return NULL;
}

LONG LJX8IF_InitializeHighSpeedDataCommunication(LONG lDeviceId, LJX8IF_ETHERNET_CONFIG *cfg,
                                                 WORD wHighSpeedPortNo,
                                                 LJX8IF_CALLBACK pCallBack,
                                                 DWORD dwProfileCount, DWORD dwThreadId) {
    ENTER("InitializeHighSpeedDataCommunication");
    Device *d = device(lDeviceId);
    if (!d) return RC_ERR_NOT_OPEN;
    if (!cfg || !pCallBack || dwProfileCount == 0 || wHighSpeedPortNo == 0 ||
        wHighSpeedPortNo == cfg->wPortNo)
        return RC_ERR_PARAMETER;
    if (d->hs_initialized) return RC_ERR_HISPEED_OPEN_YET;
    d->hs_initialized = 1;
    d->callback = pCallBack;
    d->hs_count = dwProfileCount;
    d->hs_user = dwThreadId;
    return RC_OK;
}

LONG LJX8IF_PreStartHighSpeedDataCommunication(LONG lDeviceId,
                                               LJX8IF_HIGH_SPEED_PRE_START_REQ *pReq,
                                               LJX8IF_PROFILE_INFO *pProfileInfo) {
    ENTER("PreStartHighSpeedDataCommunication");
    Device *d = device(lDeviceId);
    if (!d) return RC_ERR_NOT_OPEN;
    if (!d->hs_initialized) return RC_ERR_HISPEED_NO_DEVICE;
    if (!pReq || !pProfileInfo || pReq->bySendPosition > 2) return RC_ERR_PARAMETER;
    fill_info(pProfileInfo);
    d->hs_prestarted = 1;
    return RC_OK;
}

LONG LJX8IF_StartHighSpeedDataCommunication(LONG lDeviceId) {
    ENTER("StartHighSpeedDataCommunication");
    Device *d = device(lDeviceId);
    if (!d) return RC_ERR_NOT_OPEN;
    if (!d->hs_prestarted || d->hs_running) return RC_ERR_HISPEED_NO_DEVICE;
    d->hs_stop = 0;
    if (pthread_create(&d->hs_thread, NULL, high_speed_thread, d) != 0) return RC_ERR_PARAMETER;
    d->hs_running = 1;
    return RC_OK;
}

static LONG stop_high_speed(Device *d) {
    if (d->hs_running) {
        d->hs_stop_at = now_s();
        __sync_synchronize();
        d->hs_stop = 1;
        pthread_join(d->hs_thread, NULL);
        d->hs_running = 0;
    }
    return RC_OK;
}

LONG LJX8IF_StopHighSpeedDataCommunication(LONG lDeviceId) {
    ENTER("StopHighSpeedDataCommunication");
    Device *d = device(lDeviceId);
    if (!d) return RC_ERR_NOT_OPEN;
    return stop_high_speed(d);
}

LONG LJX8IF_FinalizeHighSpeedDataCommunication(LONG lDeviceId) {
    ENTER("FinalizeHighSpeedDataCommunication");
    Device *d = device(lDeviceId);
    if (!d) return RC_ERR_NOT_OPEN;
    stop_high_speed(d);
    d->hs_initialized = d->hs_prestarted = 0;
    return RC_OK;
}
