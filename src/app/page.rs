//! The page the app runs in, if any (the browser build): the app mirrors
//! its state to it, the current case into the URL fragment (a share link,
//! [`crate::share`]) and the solver's result into `data-` attributes, each
//! written only when it changed ([`PageSync`]). What writing means is the
//! platform's: [`Page`], which the browser entry point (`crate::web`)
//! implements and hands to [`super::TrackturnApp::with_page`]; natively
//! there is no page. So `web` depends on `app` and not the reverse.

/// Where some widgets were last drawn, in points (CSS px in the browser):
/// the page shows them in `data-widgets` ("name:x,y,w,h;…", each the
/// widget's centre and size) so that a test or an embedding page finds a
/// widget by name instead of by fixed coordinates that move with the
/// layout. Kept per context, the last place each was seen.
#[derive(Clone, Default)]
struct Marks(std::collections::BTreeMap<&'static str, [f32; 4]>);

/// Note where `response`'s widget is, under `name`. Returns the response.
pub fn mark(name: &'static str, response: egui::Response) -> egui::Response {
    let r = response.rect;
    response.ctx.data_mut(|d| {
        d.get_temp_mut_or_default::<Marks>(egui::Id::unique("page marks"))
            .0
            .insert(name, [r.center().x, r.center().y, r.width(), r.height()]);
    });
    response
}

/// The marks as the `data-widgets` attribute's text.
pub fn marks_text(ctx: &egui::Context) -> String {
    ctx.data(|d| d.get_temp::<Marks>(egui::Id::unique("page marks")))
        .unwrap_or_default()
        .0
        .iter()
        .map(|(k, [x, y, w, h])| format!("{k}:{x:.0},{y:.0},{w:.0},{h:.0}"))
        .collect::<Vec<_>>()
        .join(";")
}

/// Where the app's state is mirrored.
pub trait Page {
    /// Replace the URL fragment (without adding a history entry).
    fn write_fragment(&mut self, fragment: &str);
    /// Set these `data-*` attributes of the page.
    fn write_attributes(&mut self, attributes: &[(&'static str, String)]);
    /// The page's full address (with the current fragment), for "Copy link".
    fn href(&self) -> Option<String>;
}

/// A [`Page`] and what was last written to it, so that each frame's
/// mirror writes only what changed.
pub struct PageSync {
    page: Box<dyn Page>,
    fragment: Option<String>,
    attributes: Vec<(&'static str, String)>,
}

impl PageSync {
    pub fn new(page: Box<dyn Page>) -> PageSync {
        PageSync {
            page,
            fragment: None,
            attributes: vec![],
        }
    }

    /// Write the URL fragment, if it changed.
    pub fn fragment(&mut self, fragment: String) {
        if self.fragment.as_ref() != Some(&fragment) {
            self.page.write_fragment(&fragment);
            self.fragment = Some(fragment);
        }
    }

    /// Write the `data-*` attributes, if any changed.
    pub fn attributes(&mut self, attributes: Vec<(&'static str, String)>) {
        if self.attributes != attributes {
            self.page.write_attributes(&attributes);
            self.attributes = attributes;
        }
    }

    /// The page's full address with the current fragment.
    pub fn href(&self) -> Option<String> {
        self.page.href()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::{Arc, Mutex};

    /// A page that records what is written to it.
    #[derive(Default, Clone)]
    struct Recorder(Arc<Mutex<Vec<String>>>);

    impl Page for Recorder {
        fn write_fragment(&mut self, fragment: &str) {
            self.0.lock().unwrap().push(format!("#{fragment}"));
        }
        fn write_attributes(&mut self, attributes: &[(&'static str, String)]) {
            for (k, v) in attributes {
                self.0.lock().unwrap().push(format!("{k}={v}"));
            }
        }
        fn href(&self) -> Option<String> {
            Some("http://localhost/".into())
        }
    }

    #[test]
    fn only_changes_are_written() {
        let page = Recorder::default();
        let mut sync = PageSync::new(Box::new(page.clone()));
        sync.fragment("p=a".into());
        sync.fragment("p=a".into());
        sync.attributes(vec![("data-x", "1".into())]);
        sync.attributes(vec![("data-x", "1".into())]);
        sync.fragment("p=b".into());
        sync.attributes(vec![("data-x", "2".into())]);
        let written = page.0.lock().unwrap().clone();
        assert_eq!(written, ["#p=a", "data-x=1", "#p=b", "data-x=2"]);
        assert_eq!(sync.href().as_deref(), Some("http://localhost/"));
    }
}
