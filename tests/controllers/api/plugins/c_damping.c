/* c_damping: a controller plugin written in C11, to show the ABI works for C as it does
 * for C++. Pure joint damping, tau_i = -kd dq_i (clamped to the torque limit), with one
 * parameter, kd [Nm s/rad] in [0, 10], default 1. Needs no config file (accepts any path
 * and ignores it: a real plugin would read it). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "legd/controller/plugin_api.h"

typedef struct damping {
  int configured;
  uint32_t joint_count;
  double kd;
  double torque_limit[LEGD_MAX_JOINTS];
  legd_param_desc kd_desc;
} damping;

static void* create(void) { return calloc(1, sizeof(damping)); }

static int32_t configure(void* self, const char* path, const legd_robot_info* info, char* error_buf,
                         size_t error_len) {
  damping* d = (damping*)self;
  uint32_t i;
  (void)path;
  if (d == NULL || info == NULL || info->joint_count > LEGD_MAX_JOINTS) {
    if (error_buf != NULL && error_len > 0) {
      strncpy(error_buf, "c_damping: bad robot info", error_len - 1);
      error_buf[error_len - 1] = '\0';
    }
    return LEGD_STATUS_CONFIG_ERROR;
  }
  d->joint_count = info->joint_count;
  for (i = 0; i < d->joint_count; ++i) d->torque_limit[i] = info->torque_limit[i];
  d->kd = 1.0;
  memset(&d->kd_desc, 0, sizeof(d->kd_desc));
  strcpy(d->kd_desc.name, "kd");
  strcpy(d->kd_desc.unit, "Nm s/rad");
  strcpy(d->kd_desc.description, "joint damping");
  d->kd_desc.min = 0.0;
  d->kd_desc.max = 10.0;
  d->kd_desc.default_value = 1.0;
  d->configured = 1;
  return LEGD_STATUS_OK;
}

static int32_t activate(void* self, const legd_robot_state* state) {
  (void)state;
  return ((damping*)self)->configured ? LEGD_STATUS_OK : LEGD_STATUS_BAD_STATE;
}

static int32_t update(void* self, const legd_robot_state* state, legd_controller_output* out) {
  const damping* d = (const damping*)self;
  uint32_t i;
  for (i = 0; i < d->joint_count; ++i) {
    double tau = -d->kd * state->dq[i];
    if (tau > d->torque_limit[i]) tau = d->torque_limit[i];
    if (tau < -d->torque_limit[i]) tau = -d->torque_limit[i];
    out->tau[i] = tau;
  }
  return LEGD_STATUS_OK;
}

static int32_t deactivate(void* self) {
  (void)self;
  return LEGD_STATUS_OK;
}

static void destroy(void* self) { free(self); }

static uint32_t param_count(const void* self) {
  return ((const damping*)self)->configured ? 1u : 0u;
}

static int32_t param_describe(const void* self, uint32_t index, legd_param_desc* desc) {
  if (index >= param_count(self)) return LEGD_STATUS_INVALID_ARGUMENT;
  *desc = ((const damping*)self)->kd_desc;
  return LEGD_STATUS_OK;
}

static int32_t param_get(const void* self, uint32_t index, double* value) {
  if (index >= param_count(self)) return LEGD_STATUS_INVALID_ARGUMENT;
  *value = ((const damping*)self)->kd;
  return LEGD_STATUS_OK;
}

static int32_t param_set(void* self, uint32_t index, double value) {
  damping* d = (damping*)self;
  if (index >= param_count(self)) return LEGD_STATUS_INVALID_ARGUMENT;
  if (!isfinite(value) || value < d->kd_desc.min || value > d->kd_desc.max) {
    return LEGD_STATUS_OUT_OF_RANGE;
  }
  d->kd = value;
  return LEGD_STATUS_OK;
}

static const legd_controller_api api = {
    LEGD_CONTROLLER_ABI_VERSION,
    sizeof(legd_controller_api),
    sizeof(legd_robot_info),
    sizeof(legd_robot_state),
    sizeof(legd_controller_output),
    sizeof(legd_param_desc),
    "c_damping",
    "0.1.0",
    create,
    configure,
    activate,
    update,
    deactivate,
    destroy,
    param_count,
    param_describe,
    param_get,
    param_set,
};

LEGD_PLUGIN_EXPORT const legd_controller_api* legd_controller_entry(void) { return &api; }
