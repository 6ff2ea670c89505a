/*
 * A fake of Keyence's LJ-X8000 Communication Library (LJX8_IF) for the binding's tests.
 *
 * It exports the functions app/cell/ljx.py calls, with the struct layouts that module declares,
 * and behaves like a controller with an LJ-X8200 head (full Z range 68 mm) without any network:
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
 *
 * Synthetic profile, row i (trigger order since measurement start), column j of P, with the
 * configured Z window centre zc and range R (0.01 um):
 *   h = zc + (j - P/2)                    a plane tilted by 0.01 um per column
 *       + R/8       if j >= P/2           a step
 *       - R/4       if P/8 <= j < P/4 and (i / 16) odd      a hole, every other 16 rows
 *   column 3 + (i % 4) holds special value 0x80000000 + (i % 4): alarm, invalid, dead zone,
 *   not processed in turn; luminance = (i + j) % 1024.
 * Trigger count of row i is i + 1; encoder count is 1000 + 4 i (per acquisition: a batch or
 * a high-speed session). Batches fill at the sampling frequency from LJX8IF_StartMeasure.
 *
 * Fake-only introspection: FakeLjx_Count(name) is how often that function was called.
 */
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef uint8_t BYTE;
typedef uint16_t WORD;
typedef uint32_t DWORD;
typedef int32_t LONG;

#define RC_OK 0x0000
#define RC_ERR_OPEN 0x1000
#define RC_ERR_NOT_OPEN 0x1001
#define RC_ERR_PARAMETER 0x1006
#define RC_ERR_HISPEED_NO_DEVICE 0x1009
#define RC_ERR_HISPEED_OPEN_YET 0x100A
#define RC_ERR_BUFFER_SHORT 0x100C

#define MAX_DEVICES 6
#define MAX_POINTS 3200
#define FULL_RANGE 6800000 /* 68 mm in 0.01 um */

/* setting addresses, mirrored from app/cell/ljx.py */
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

static void write_profile(Device *d, DWORD i, BYTE *out) {
    DWORD p = points();
    int32_t range_code = setting_value(d, CAT_PROFILE, ITEM_Z_RANGE, 0);
    int32_t range = FULL_RANGE >> (range_code < 0 || range_code > 4 ? 0 : range_code);
    int32_t zc = setting_value(d, CAT_PROFILE, ITEM_Z_CENTER, 0);
    LJX8IF_PROFILE_HEADER h = {0, i + 1, (LONG)(1000 + 4 * (int64_t)i), {0, 0, 0}};
    memcpy(out, &h, sizeof h);
    int32_t *words = (int32_t *)(out + sizeof h);
    for (DWORD j = 0; j < p; j++) {
        int32_t v = zc + ((int32_t)j - (int32_t)(p / 2));
        if (j >= p / 2) v += range / 8;
        if (j >= p / 8 && j < p / 4 && (i / 16) % 2 == 1) v -= range / 4;
        if (j == 3 + i % 4) v = (int32_t)(0x80000000u + i % 4);
        words[j] = v;
        if (luminance()) words[p + j] = (int32_t)((i + j) % 1024);
    }
    memset(out + sizeof h + 4u * p * (luminance() ? 2 : 1), 0, 4);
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
    for (int k = 0; k < MAX_DEVICES; k++)
        if (devices[k].hs_running) stop_high_speed(&devices[k]);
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
    for (DWORD k = 0; k < count; k++)
        write_profile(d, pReq->dwGetProfileNo + k, (BYTE *)pdwBatchData + k * profile_bytes());
    return RC_OK;
}

/* ---- high-speed communication ---- */

static void *high_speed_thread(void *arg) {
    Device *d = arg;
    size_t size = profile_bytes();
    BYTE *buffer = malloc(size * d->hs_count);
    if (!buffer) return NULL;
    double period = d->hs_count / sampling_hz(d);
    long interrupt_after = env_long("FAKE_LJX_HS_INTERRUPT_AFTER", -1);
    struct timespec next;
    clock_gettime(CLOCK_MONOTONIC, &next);
    DWORD row = 0;
    for (long sent = 0; !d->hs_stop; sent++) {
        long ns = next.tv_nsec + (long)(period * 1e9);
        next.tv_sec += ns / 1000000000L;
        next.tv_nsec = ns % 1000000000L;
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL);
        if (d->hs_stop) break;
        if (sent == interrupt_after) {
            d->callback(buffer, (DWORD)size, 0, 0x1, d->hs_user);
            break;
        }
        for (DWORD k = 0; k < d->hs_count; k++) write_profile(d, row + k, buffer + k * size);
        row += d->hs_count;
        d->callback(buffer, (DWORD)size, d->hs_count, 0, d->hs_user);
    }
    free(buffer);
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
