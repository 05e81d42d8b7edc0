//! Which request layout the node's services answer in: rmw_cyclonedds_cpp puts a service
//! request's id in the payload, rmw_fastrtps_cpp (the default RMW) in the DDS sample info, and a
//! ROS 2 process picks its RMW from `RMW_IMPLEMENTATION`, so the node does too.

use ros2_client::ServiceMapping;

/// The service request layout in force, chosen from `RMW_IMPLEMENTATION` as a ROS 2 process
/// chooses its RMW.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum ServiceLayout {
    /// rmw_fastrtps_cpp's (the default): ros2-client's `ServiceMapping::Enhanced`.
    FastDds,
    /// rmw_cyclonedds_cpp's: `ServiceMapping::Cyclone`.
    Cyclone,
}

impl ServiceLayout {
    pub fn from_env() -> Self {
        Self::of(std::env::var("RMW_IMPLEMENTATION").ok().as_deref())
    }

    fn of(rmw: Option<&str>) -> Self {
        match rmw.map(str::trim) {
            Some("rmw_cyclonedds_cpp") => ServiceLayout::Cyclone,
            _ => ServiceLayout::FastDds,
        }
    }

    pub fn mapping(self) -> ServiceMapping {
        match self {
            ServiceLayout::FastDds => ServiceMapping::Enhanced,
            ServiceLayout::Cyclone => ServiceMapping::Cyclone,
        }
    }

    pub fn describe(self) -> &'static str {
        match self {
            ServiceLayout::FastDds => {
                "services answer in rmw_fastrtps_cpp's request layout (RMW_IMPLEMENTATION=rmw_cyclonedds_cpp selects Cyclone DDS's)"
            }
            ServiceLayout::Cyclone => {
                "services answer in rmw_cyclonedds_cpp's request layout (from RMW_IMPLEMENTATION)"
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::ServiceLayout;

    #[test]
    fn the_layout_follows_rmw_implementation() {
        assert_eq!(ServiceLayout::of(None), ServiceLayout::FastDds);
        assert_eq!(
            ServiceLayout::of(Some("rmw_fastrtps_cpp")),
            ServiceLayout::FastDds
        );
        assert_eq!(
            ServiceLayout::of(Some("rmw_cyclonedds_cpp")),
            ServiceLayout::Cyclone
        );
        assert_eq!(
            ServiceLayout::of(Some(" rmw_cyclonedds_cpp ")),
            ServiceLayout::Cyclone
        );
    }
}
